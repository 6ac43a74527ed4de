// One numeric code path for a single instance (T = double) and for a packet of kLanes instances
// (T = Packet, an Eigen fixed-size array that maps onto the CPU's SIMD registers). The dynamics,
// reward and observation are templates over T; these helpers give both types the same
// vocabulary. No trigonometric function here calls libm, so a packet never falls back to a
// scalar loop: atan2 reduces to atan on [0, 1], a fitted polynomial.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace truav::sim {

// Instances per packet: 8 doubles, one AVX-512 register or two AVX2 ones. Wider packets spill the
// derivative's temporaries to memory: with AVX2, 8 lanes step the batch 20-50 % faster than 32
// (truav_env_bench, interleaved runs); the lanes never interact, so the results are the same bits.
inline constexpr int kLanes = 8;
using Packet = Eigen::Array<double, kLanes, 1>;

inline constexpr double kPi = 3.14159265358979323846;

// The packet helpers below are tiny and called in the innermost loop; inlining them lets the
// compiler keep packets in registers across the whole derivative.
#define TRUAV_INLINE inline __attribute__((always_inline))

TRUAV_INLINE double Select(bool c, double a, double b) { return c ? a : b; }
template <class C>
TRUAV_INLINE Packet Select(const C& c, const Packet& a, const Packet& b) {
  return c.select(a, b);
}

TRUAV_INLINE double Sqrt(double x) { return std::sqrt(x); }
TRUAV_INLINE Packet Sqrt(const Packet& x) { return x.sqrt(); }
TRUAV_INLINE double Exp(double x) { return std::exp(x); }
TRUAV_INLINE Packet Exp(const Packet& x) { return x.exp(); }
TRUAV_INLINE double Abs(double x) { return std::abs(x); }
TRUAV_INLINE Packet Abs(const Packet& x) { return x.abs(); }
TRUAV_INLINE double Min(double a, double b) { return a < b ? a : b; }
TRUAV_INLINE Packet Min(const Packet& a, const Packet& b) { return a.min(b); }
TRUAV_INLINE Packet Min(const Packet& a, double b) { return a.min(b); }
TRUAV_INLINE double Max(double a, double b) { return a > b ? a : b; }
TRUAV_INLINE Packet Max(const Packet& a, const Packet& b) { return a.max(b); }
TRUAV_INLINE Packet Max(const Packet& a, double b) { return a.max(b); }
TRUAV_INLINE double Clamp(double x, double lo, double hi) { return Min(Max(x, lo), hi); }
TRUAV_INLINE Packet Clamp(const Packet& x, double lo, double hi) { return x.max(lo).min(hi); }
TRUAV_INLINE double Broadcast(double v, double) { return v; }
TRUAV_INLINE Packet Broadcast(double v, const Packet&) { return Packet::Constant(v); }

// atan(x) for x in [0, 1]: x g(x^2), g a degree-16 polynomial fitted to atan(x)/x at 2000
// Chebyshev nodes of [0, 1] (absolute error < 1e-13 on [0, 1]). No division, so a packet costs
// 17 fused multiply-adds.
template <class T>
TRUAV_INLINE T AtanUnit(const T& x) {
  static constexpr double kC[17] = {
      1.0000000000000426,   -0.3333333333300299,   0.19999999966905418,  -0.14285712968379416,
      0.1111108338786012,   -0.09090552917948004,  0.07689264847677771,  -0.06648389188174744,
      0.05802118113973633,  -0.04998367349864785,  0.04090201573856502,  -0.030120264237398338,
      0.018730439940658726, -0.009167478660085202, 0.003242559381825547, -0.0007272072961717293,
      7.699293962869503e-05};
  const T z = x * x;
  T g = Broadcast(kC[16], x);
  for (int k = 15; k >= 0; --k) g = g * z + kC[k];
  return x * g;
}

// atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0.
template <class T>
TRUAV_INLINE T Atan2(const T& y, const T& x) {
  T ax = Abs(x), ay = Abs(y);
  T hi = Max(ax, ay), lo = Min(ax, ay);
  T t = lo / Select(hi > 0.0, hi, Broadcast(1.0, hi));
  T a = AtanUnit(t);
  a = Select(ay > ax, kPi / 2 - a, a);
  a = Select(x < 0.0, kPi - a, a);
  return Select(y < 0.0, -a, a);
}

}  // namespace truav::sim
