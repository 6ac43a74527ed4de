// One numeric code path for a single instance (T = double) and for a packet of kLanes instances
// (T = Packet, an Eigen fixed-size array that maps onto the CPU's SIMD registers). The dynamics,
// reward and observation are templates over T; these helpers give both types the same
// vocabulary. No trigonometric function here calls libm, so a packet never falls back to a
// scalar loop: atan and atan2 are Cephes' double-precision rational approximation.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace truav::sim {

// Instances per packet: 8 doubles fill an AVX-512 register; on narrower ISAs Eigen splits it.
inline constexpr int kLanes = 8;
using Packet = Eigen::Array<double, kLanes, 1>;

inline constexpr double kPi = 3.14159265358979323846;

inline double Select(bool c, double a, double b) { return c ? a : b; }
template <class C>
Packet Select(const C& c, const Packet& a, const Packet& b) {
  return c.select(a, b);
}

inline double Sqrt(double x) { return std::sqrt(x); }
inline Packet Sqrt(const Packet& x) { return x.sqrt(); }
inline double Exp(double x) { return std::exp(x); }
inline Packet Exp(const Packet& x) { return x.exp(); }
inline double Abs(double x) { return std::abs(x); }
inline Packet Abs(const Packet& x) { return x.abs(); }
inline double Min(double a, double b) { return a < b ? a : b; }
inline Packet Min(const Packet& a, const Packet& b) { return a.min(b); }
inline Packet Min(const Packet& a, double b) { return a.min(b); }
inline double Max(double a, double b) { return a > b ? a : b; }
inline Packet Max(const Packet& a, const Packet& b) { return a.max(b); }
inline Packet Max(const Packet& a, double b) { return a.max(b); }
inline double Clamp(double x, double lo, double hi) { return Min(Max(x, lo), hi); }
inline Packet Clamp(const Packet& x, double lo, double hi) { return x.max(lo).min(hi); }
inline double Broadcast(double v, double) { return v; }
inline Packet Broadcast(double v, const Packet&) { return Packet::Constant(v); }

// Sign with sign(0) = 0.
template <class T>
T Sign(const T& x) {
  return Select(x > 0.0, Broadcast(1.0, x), Select(x < 0.0, Broadcast(-1.0, x), Broadcast(0.0, x)));
}

// atan(x) for x in [0, 1] (Cephes atan.c, relative error ~1e-16).
template <class T>
T AtanUnit(const T& x) {
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  const auto big = x > 0.66;
  T xr = Select(big, (x - 1.0) / (x + 1.0), x);
  T y0 = Select(big, Broadcast(kPi / 4, x), Broadcast(0.0, x));
  T z = xr * xr;
  T p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
          7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
        6.485021904942025371773e1;
  T q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
          4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
        1.945506571482613964425e2;
  T r = xr * (z * p / q) + xr;
  r = r + Select(big, Broadcast(0.25 * kMoreBits, x), Broadcast(0.0, x));
  return y0 + r;
}

// atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0.
template <class T>
T Atan2(const T& y, const T& x) {
  T ax = Abs(x), ay = Abs(y);
  T hi = Max(ax, ay), lo = Min(ax, ay);
  T t = lo / Select(hi > 0.0, hi, Broadcast(1.0, hi));
  T a = AtanUnit(t);
  a = Select(ay > ax, kPi / 2 - a, a);
  a = Select(x < 0.0, kPi - a, a);
  return Select(y < 0.0, -a, a);
}

}  // namespace truav::sim
