// The tilt-rotor's equations of motion (paper Eq. 1-5), written once as templates over T = double
// (one instance) or T = Packet (kLanes instances in SIMD registers).
//
// Frames (docs/model.md): world W is x forward, y left, z up; body B is FLU. The attitude is
// the unit quaternion q_WB (body to world). Positive pitch (rotation about +y_B) is nose DOWN.
// Aerodynamic coefficients use the usual FRD convention; AeroWrench converts at its boundary.
#pragma once

#include <array>
#include <cmath>

#include "common/sim/params.h"
#include "common/sim/simd.h"

namespace truav::sim {

// Indices into the state vector x = (p_W, v_B, q_WB, w_B, thrust).
enum StateIndex : int {
  kPx = 0,
  kPy,
  kPz,  // position in W (m)
  kVx,
  kVy,
  kVz,  // velocity of the body in W, expressed in B: (u, v, w) (m/s)
  kQw,
  kQx,
  kQy,
  kQz,  // attitude quaternion q_WB (unit)
  kWx,
  kWy,
  kWz,  // body rates (p, q, r) (rad/s)
  kT1,
  kT2,
  kT3,
  kT4,  // actual thrust of each motor (N), first-order lag of the command
  kStateSize
};
inline constexpr int kNumMotors = 4;

template <class T>
using State = std::array<T, kStateSize>;

template <class T>
struct Vec3 {
  T x, y, z;
};

// Force and moment about the centre of mass, both in B (N, N m).
template <class T>
struct Wrench {
  Vec3<T> force_B, moment_B;
};

// Columns of the rotation matrix R_WB (body to world) from a unit quaternion.
template <class T>
struct Rotation {
  T r00, r01, r02, r10, r11, r12, r20, r21, r22;
};

template <class T>
Rotation<T> RotationFromQuaternion(const T& w, const T& x, const T& y, const T& z) {
  Rotation<T> R;
  R.r00 = 1.0 - 2.0 * (y * y + z * z);
  R.r01 = 2.0 * (x * y - w * z);
  R.r02 = 2.0 * (x * z + w * y);
  R.r10 = 2.0 * (x * y + w * z);
  R.r11 = 1.0 - 2.0 * (x * x + z * z);
  R.r12 = 2.0 * (y * z - w * x);
  R.r20 = 2.0 * (x * z - w * y);
  R.r21 = 2.0 * (y * z + w * x);
  R.r22 = 1.0 - 2.0 * (x * x + y * y);
  return R;
}

// The parameters of one instance (T = double) or of each lane of a packet (T = Packet) that an
// episode may draw (sim.disturbances.randomisation and .actuators), with the air's velocity.
// NominalModel gives the config's values, so without disturbances every lane holds the same
// numbers in the same operations as before the model existed (bit for bit).
template <class T>
struct Model {
  T inv_mass, mg;         // 1 / m, m g
  T J[3][3], Ji[3][3];    // inertia about the CoM and its inverse
  T lx, ly;               // rotor arms
  T inv_tau[kNumMotors];  // 1 / motor time constant (0: instant, see Rk4Step)
  // The aerodynamic coefficients that randomisation scales.
  T cl0, cl_alpha, cl_q, cd0, cm0, cm_alpha, cm_q, cy_beta, cl_beta, cn_beta, cl_p, cn_r;
  T wind_x, wind_y, wind_z;    // air velocity in W (m/s)
  bool has_cg_offset = false;  // when true, moments act about (cg_x, cg_y, cg_z) in B
  T cg_x, cg_y, cg_z;
};

template <class T>
Model<T> NominalModel(const SimParams& p, const T& like) {
  Model<T> m;
  auto b = [&](double v) { return Broadcast(v, like); };
  m.inv_mass = b(1.0 / p.mass_kg);
  m.mg = b(p.mass_kg * p.gravity_m_s2);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      m.J[i][j] = b(p.inertia_kg_m2(i, j));
      m.Ji[i][j] = b(p.inertia_inv(i, j));
    }
  }
  m.lx = b(p.lx_m);
  m.ly = b(p.ly_m);
  const double inv_tau = p.motor_tau_s > 0 ? 1.0 / p.motor_tau_s : 0.0;
  for (int i = 0; i < kNumMotors; ++i) m.inv_tau[i] = b(inv_tau);
  const config::Aero& a = p.aero;
  m.cl0 = b(a.cl0());
  m.cl_alpha = b(a.cl_alpha_per_rad());
  m.cl_q = b(a.cl_q());
  m.cd0 = b(a.cd0());
  m.cm0 = b(a.cm0());
  m.cm_alpha = b(a.cm_alpha_per_rad());
  m.cm_q = b(a.cm_q());
  m.cy_beta = b(a.cy_beta_per_rad());
  m.cl_beta = b(a.cl_beta_per_rad());
  m.cn_beta = b(a.cn_beta_per_rad());
  m.cl_p = b(a.cl_p());
  m.cn_r = b(a.cn_r());
  m.wind_x = b(p.wind_W_m_s.x());
  m.wind_y = b(p.wind_W_m_s.y());
  m.wind_z = b(p.wind_W_m_s.z());
  m.cg_x = m.cg_y = m.cg_z = b(0.0);
  return m;
}

// Eq. 3-4: rotor force and moment F_T^B, M_T^B = A(i_t) T, with sin/cos of the tilt angle.
template <class T>
Wrench<T> RotorWrench(const SimParams& p, const Model<T>& md, const T& s, const T& c, const T& t1,
                      const T& t2, const T& t3, const T& t4) {
  const T front = t1 + t2, front_diff = t1 - t2;
  Wrench<T> w;
  w.force_B.x = s * front;                                                   // row 1
  w.force_B.y = 0.0 * front;                                                 // row 2
  w.force_B.z = c * front + t3 + t4;                                         // row 3
  w.moment_B.x = (md.ly * c - p.k_m * s) * front_diff - md.ly * (t3 - t4);   // row 4
  w.moment_B.y = -md.lx * c * front + md.lx * (t3 + t4);                     // row 5
  w.moment_B.z = -(md.ly * s + p.k_m * c) * front_diff - p.k_m * (t3 - t4);  // row 6
  return w;
}
template <class T>
Wrench<T> RotorWrench(const SimParams& p, const T& s, const T& c, const T& t1, const T& t2,
                      const T& t3, const T& t4) {
  return RotorWrench(p, NominalModel(p, s), s, c, t1, t2, t3, t4);
}

// Eq. 5: aerodynamic force and moment in B for the air-relative velocity (u, v, w)_B and body
// rates (p, q, r)_B, FLU. Stall blend sigma of Beard & McLain (Eq. 4.10) applied to lift, drag
// and pitching moment; wing alpha = body alpha + incidence. Rate damping is written as (0.25 rho V
// S) * chord * rate, i.e. Q S c / (2V) * rate, so it stays finite (and vanishes) as V -> 0.
template <class T>
Wrench<T> AeroWrench(const SimParams& p, const Model<T>& md, const T& u, const T& v_flu,
                     const T& w_flu, const T& p_rate, const T& q_flu, const T& r_flu) {
  const config::Aero& a = p.aero;
  // FRD components.
  const T v = -v_flu, w = -w_flu, q = -q_flu, r = -r_flu;
  const T vxz2 = u * u + w * w;
  const T vxz = Sqrt(vxz2);
  const T V2 = vxz2 + v * v;
  const T V = Sqrt(V2);
  const T beta = Atan2(v, vxz);  // sideslip, = asin(v / V)
  const auto has_xz = vxz > 1e-12;
  const T inv_vxz = 1.0 / Select(has_xz, vxz, Broadcast(1.0, vxz));
  const T sa = Select(has_xz, T(w * inv_vxz), Broadcast(0.0, u));
  const T ca = Select(has_xz, T(u * inv_vxz), Broadcast(1.0, u));
  // Wing angle of attack aw = body alpha + incidence, wrapped to (-pi, pi] so that every
  // coefficient below is continuous when the vehicle flies backwards.
  const T saw = sa * p.cos_incidence + ca * p.sin_incidence;
  const T caw = ca * p.cos_incidence - sa * p.sin_incidence;
  const T aw = Atan2(saw, caw);
  // Stall blend sigma(aw) (B&M 4.10).
  const double M = a.stall_blend_rate(), a0 = a.stall_alpha0_rad();
  // (1 + e1)(1 + e2) = 1 + e1 + e2 + e1 e2 with e1 e2 = exp(2 M a0), a constant.
  const T e1 = Exp(-M * (aw - a0)), e2 = Exp(M * (aw + a0));
  const T num = 1.0 + e1 + e2;
  const T sigma = num / (num + std::exp(2.0 * M * a0));
  // Attached flow: linear lift, parabolic drag polar, linear moment. Separated flow (sigma -> 1):
  // flat plate with normal-force coefficient 2 sin^2(aw), i.e. lift 2 sign sin^2 cos (B&M 4.10)
  // and drag 2 |sin|^3, and a restoring moment cm_alpha sin(aw). The blend makes every
  // coefficient continuous at any angle, including aw = +-pi when flying backwards.
  const T cl_lin = md.cl0 + md.cl_alpha * aw;
  const T cl_plate = 2.0 * saw * Abs(saw) * caw;
  const T cl = (1.0 - sigma) * cl_lin + sigma * cl_plate;
  const T cd_att = md.cd0 + cl_lin * cl_lin / (kPi * a.oswald_efficiency() * p.aspect_ratio);
  const T cd_plate = md.cd0 + 2.0 * Abs(T(saw * saw * saw));
  const T cd = (1.0 - sigma) * cd_att + sigma * cd_plate;
  const T cm = (1.0 - sigma) * (md.cm0 + md.cm_alpha * aw) + sigma * (md.cm_alpha * saw);

  // Longitudinal forces and the pitching moment see the flow normal to the span (simple sweep
  // theory: a yawed wing's section forces follow V cos(beta) = |(u, w)|); lateral ones see V.
  // Without this the forces would jump as the air passes through the span direction
  // (|(u, w)| -> 0 with v != 0, where alpha is undefined), a common state when hovering with
  // lateral drift.
  const double rho_s = a.air_density_kg_m3() * a.wing_area_m2();
  const T qs_lon = 0.5 * rho_s * vxz2;    // Q S with V cos(beta)
  const T damp_lon = 0.25 * rho_s * vxz;  // Q S / (2 V cos(beta))
  const T qs = 0.5 * rho_s * V2;          // Q S
  const T damp = 0.25 * rho_s * V;        // Q S / (2 V)
  const double b = a.wing_span_m(), c = a.wing_chord_m();
  const T lift = qs_lon * cl + damp_lon * c * md.cl_q * q;
  const T drag = qs_lon * cd;
  // Stability axes to body (FRD): R_A^B of Eq. 5, rotation by the body alpha (sa, ca).
  const T fx = -drag * ca + lift * sa;
  const T fz = -drag * sa - lift * ca;
  const T fy = qs * md.cy_beta * beta;
  const T l = qs * b * md.cl_beta * beta + damp * b * b * md.cl_p * p_rate;
  const T m = qs_lon * c * cm + damp_lon * c * c * md.cm_q * q;
  const T n = qs * b * md.cn_beta * beta + damp * b * b * md.cn_r * r;
  Wrench<T> out;
  out.force_B = {fx, -fy, -fz};  // back to FLU
  out.moment_B = {l, -m, -n};
  return out;
}
template <class T>
Wrench<T> AeroWrench(const SimParams& p, const T& u, const T& v_flu, const T& w_flu,
                     const T& p_rate, const T& q_flu, const T& r_flu) {
  return AeroWrench(p, NominalModel(p, u), u, v_flu, w_flu, p_rate, q_flu, r_flu);
}

// Total force and moment in B (Eq. 2): gravity + rotors + aerodynamics; sin/cos of the tilt.
// R is R_WB of x's quaternion (the caller has it already).
template <class T>
Wrench<T> TotalWrench(const SimParams& p, const Model<T>& md, const State<T>& x,
                      const Rotation<T>& R, const T& sin_tilt, const T& cos_tilt) {
  // Wind in B: R^T wind_W. Air-relative velocity v_air_B = v_B - wind_B.
  const T wind_u = R.r00 * md.wind_x + R.r10 * md.wind_y + R.r20 * md.wind_z;
  const T wind_v = R.r01 * md.wind_x + R.r11 * md.wind_y + R.r21 * md.wind_z;
  const T wind_w = R.r02 * md.wind_x + R.r12 * md.wind_y + R.r22 * md.wind_z;
  Wrench<T> total = RotorWrench(p, md, sin_tilt, cos_tilt, x[kT1], x[kT2], x[kT3], x[kT4]);
  const Wrench<T> aero = AeroWrench(p, md, T(x[kVx] - wind_u), T(x[kVy] - wind_v),
                                    T(x[kVz] - wind_w), x[kWx], x[kWy], x[kWz]);
  const T rotor_fx = total.force_B.x, rotor_fy = total.force_B.y, rotor_fz = total.force_B.z;
  // Gravity in B: R^T (0, 0, -m g).
  const T& mg = md.mg;
  total.force_B.x = total.force_B.x + aero.force_B.x - mg * R.r20;
  total.force_B.y = total.force_B.y + aero.force_B.y - mg * R.r21;
  total.force_B.z = total.force_B.z + aero.force_B.z - mg * R.r22;
  total.moment_B.x = total.moment_B.x + aero.moment_B.x;
  total.moment_B.y = total.moment_B.y + aero.moment_B.y;
  total.moment_B.z = total.moment_B.z + aero.moment_B.z;
  if (md.has_cg_offset) {
    // Rotor and aerodynamic forces act at points fixed to the rotor frame, whose moments above
    // are about its centre; about the CoM at d they gain -d x F (gravity acts at the CoM).
    const T fx = rotor_fx + aero.force_B.x, fy = rotor_fy + aero.force_B.y,
            fz = rotor_fz + aero.force_B.z;
    total.moment_B.x = total.moment_B.x - (md.cg_y * fz - md.cg_z * fy);
    total.moment_B.y = total.moment_B.y - (md.cg_z * fx - md.cg_x * fz);
    total.moment_B.z = total.moment_B.z - (md.cg_x * fy - md.cg_y * fx);
  }
  return total;
}
template <class T>
Wrench<T> TotalWrench(const SimParams& p, const State<T>& x, const Rotation<T>& R,
                      const T& sin_tilt, const T& cos_tilt) {
  return TotalWrench(p, NominalModel(p, sin_tilt), x, R, sin_tilt, cos_tilt);
}

// dx/dt for thrust commands cmd (N) (Eq. 1 solved for the accelerations):
//   v_B' = F_B / m - w_B x v_B,   w_B' = J^-1 (M_B - w_B x J w_B),   p_W' = R_WB v_B,
//   q' = 0.5 q (0, w_B),          T' = (cmd - T) / tau  (0 when tau = 0: T follows cmd at once).
template <class T>
State<T> Derivative(const SimParams& p, const Model<T>& md, const State<T>& x,
                    const std::array<T, 4>& cmd, const T& sin_tilt, const T& cos_tilt) {
  const Rotation<T> R = RotationFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
  const Wrench<T> f = TotalWrench(p, md, x, R, sin_tilt, cos_tilt);
  const T &u = x[kVx], &v = x[kVy], &w = x[kVz];
  const T &wx = x[kWx], &wy = x[kWy], &wz = x[kWz];
  State<T> d;
  d[kPx] = R.r00 * u + R.r01 * v + R.r02 * w;
  d[kPy] = R.r10 * u + R.r11 * v + R.r12 * w;
  d[kPz] = R.r20 * u + R.r21 * v + R.r22 * w;
  const T& inv_m = md.inv_mass;
  d[kVx] = f.force_B.x * inv_m - (wy * w - wz * v);
  d[kVy] = f.force_B.y * inv_m - (wz * u - wx * w);
  d[kVz] = f.force_B.z * inv_m - (wx * v - wy * u);
  const auto& J = md.J;
  const auto& Ji = md.Ji;
  const T hx = J[0][0] * wx + J[0][1] * wy + J[0][2] * wz;
  const T hy = J[1][0] * wx + J[1][1] * wy + J[1][2] * wz;
  const T hz = J[2][0] * wx + J[2][1] * wy + J[2][2] * wz;
  const T mx = f.moment_B.x - (wy * hz - wz * hy);
  const T my = f.moment_B.y - (wz * hx - wx * hz);
  const T mz = f.moment_B.z - (wx * hy - wy * hx);
  d[kWx] = Ji[0][0] * mx + Ji[0][1] * my + Ji[0][2] * mz;
  d[kWy] = Ji[1][0] * mx + Ji[1][1] * my + Ji[1][2] * mz;
  d[kWz] = Ji[2][0] * mx + Ji[2][1] * my + Ji[2][2] * mz;
  const T &qw = x[kQw], &qx = x[kQx], &qy = x[kQy], &qz = x[kQz];
  d[kQw] = -0.5 * (qx * wx + qy * wy + qz * wz);
  d[kQx] = 0.5 * (qw * wx + qy * wz - qz * wy);
  d[kQy] = 0.5 * (qw * wy - qx * wz + qz * wx);
  d[kQz] = 0.5 * (qw * wz + qx * wy - qy * wx);
  for (int i = 0; i < kNumMotors; ++i) d[kT1 + i] = (cmd[i] - x[kT1 + i]) * md.inv_tau[i];
  return d;
}
template <class T>
State<T> Derivative(const SimParams& p, const State<T>& x, const std::array<T, 4>& cmd,
                    const T& sin_tilt, const T& cos_tilt) {
  return Derivative(p, NominalModel(p, sin_tilt), x, cmd, sin_tilt, cos_tilt);
}

// Tilt sine and cosine at the three RK4 stage times t, t + h/2, t + h of one substep.
template <class T>
struct StageTilt {
  T s[3], c[3];
};

// One classical RK4 step of length h with the commands held; normalises the quaternion after.
// With tau = 0 the motors are set to the command first and stay there.
template <class T>
void Rk4Step(const SimParams& p, const Model<T>& md, State<T>& x, const std::array<T, 4>& cmd,
             double h, const StageTilt<T>& tilt) {
  if (p.motor_tau_s <= 0) {
    for (int i = 0; i < kNumMotors; ++i) x[kT1 + i] = cmd[i];
  }
  auto axpy = [](const State<T>& a, const State<T>& k, double s) {
    State<T> r;
    for (int i = 0; i < kStateSize; ++i) r[i] = a[i] + s * k[i];
    return r;
  };
  const State<T> k1 = Derivative(p, md, x, cmd, tilt.s[0], tilt.c[0]);
  const State<T> k2 = Derivative(p, md, axpy(x, k1, h / 2), cmd, tilt.s[1], tilt.c[1]);
  const State<T> k3 = Derivative(p, md, axpy(x, k2, h / 2), cmd, tilt.s[1], tilt.c[1]);
  const State<T> k4 = Derivative(p, md, axpy(x, k3, h), cmd, tilt.s[2], tilt.c[2]);
  for (int i = 0; i < kStateSize; ++i) {
    x[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  const T n = Sqrt(x[kQw] * x[kQw] + x[kQx] * x[kQx] + x[kQy] * x[kQy] + x[kQz] * x[kQz]);
  const T inv_n = 1.0 / n;
  for (int i = kQw; i <= kQz; ++i) x[i] = x[i] * inv_n;
}
template <class T>
void Rk4Step(const SimParams& p, State<T>& x, const std::array<T, 4>& cmd, double h,
             const StageTilt<T>& tilt) {
  Rk4Step(p, NominalModel(p, x[0]), x, cmd, h, tilt);
}

// ZYX Euler angles (roll, pitch, yaw) of q_WB: R_WB = Rz(yaw) Ry(pitch) Rx(roll).
template <class T>
Vec3<T> EulerFromQuaternion(const T& w, const T& x, const T& y, const T& z) {
  const Rotation<T> R = RotationFromQuaternion(w, x, y, z);
  Vec3<T> e;
  e.x = Atan2(R.r21, R.r22);
  e.y = Atan2(T(-R.r20), Sqrt(R.r21 * R.r21 + R.r22 * R.r22));
  e.z = Atan2(R.r10, R.r00);
  return e;
}

// Unit quaternion q_WB of ZYX Euler angles (scalar only; used at reset).
std::array<double, 4> QuaternionFromEuler(double roll, double pitch, double yaw);

}  // namespace truav::sim
