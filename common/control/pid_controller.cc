#include "common/control/pid_controller.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "common/control/allocation.h"
#include "common/sim/tilt.h"

namespace truav::control {

double Scheduled::At(double tilt_rad) const {
  const auto& v = at_0_30_60_90_deg;
  const double x = std::clamp(tilt_rad / (sim::kPi / 6.0), 0.0, 3.0);
  const int k = std::min(static_cast<int>(x), 2);
  return v[k] + (x - k) * (v[k + 1] - v[k]);
}

PidController::PidController(const sim::SimParams& params, const PidGains& gains, int num_envs)
    : p_(params), g_(gains), mem_(std::max(1, num_envs)) {}

void PidController::Reset(int i) { mem_[i] = Memory{}; }

void PidController::Act(const sim::BatchEnv& env, double* actions) {
  const bool sensed = env.disturbances().changes_observations();
  for (int i = 0; i < env.num_envs(); ++i) {
    sim::State<double> x = env.state(i);
    if (sensed) {
      // With sensor noise, the controller flies on what it observes, as a policy does: the
      // observed position, velocity, attitude and rates in place of the true ones.
      const double* o = env.observations() + static_cast<size_t>(i) * sim::kObsDim;
      x[sim::kPy] = o[0];
      x[sim::kPz] = o[1];
      x[sim::kVx] = o[2];
      x[sim::kVy] = o[3];
      x[sim::kVz] = o[4];
      const std::array<double, 4> q = sim::QuaternionFromEuler(o[5], o[6], o[7]);
      for (int k = 0; k < 4; ++k) x[sim::kQw + k] = q[k];
      x[sim::kWx] = o[8];
      x[sim::kWy] = o[9];
      x[sim::kWz] = o[10];
    }
    const auto a = ActOne(i, x, env.snapshot(i).time_s);
    std::copy(a.begin(), a.end(), actions + static_cast<size_t>(i) * sim::kActDim);
  }
}

std::array<double, sim::kActDim> PidController::ActOne(int i, const sim::State<double>& x,
                                                       double t_s) {
  using Eigen::Vector3d;
  Memory& m = mem_[i];
  const double dt = p_.dt_s, g = p_.gravity_m_s2;
  const auto& target = p_.episode.target();
  // The tilt the motors will act at over this step (its midpoint).
  const double tilt = sim::TiltAngle(p_.tilt_schedule, t_s + 0.5 * dt, p_.tilt_duration_s);

  const Eigen::Quaterniond q_WB(x[sim::kQw], x[sim::kQx], x[sim::kQy], x[sim::kQz]);
  const Eigen::Matrix3d R_WB = q_WB.toRotationMatrix();
  const Vector3d p_W(x[sim::kPx], x[sim::kPy], x[sim::kPz]);
  const Vector3d v_B(x[sim::kVx], x[sim::kVy], x[sim::kVz]);
  const Vector3d w_B(x[sim::kWx], x[sim::kWy], x[sim::kWz]);
  const Vector3d v_W = R_WB * v_B;

  // Outer loops: desired world acceleration (m/s^2).
  const double ez = target.z_m() - p_W.z();
  m.z_integral = std::clamp(m.z_integral + ez * dt, -g_.z_integral_max_m_s, g_.z_integral_max_m_s);
  const double az =
      std::clamp(g_.kp_z_1_s2 * ez - g_.kd_z_1_s * v_W.z() + g_.ki_z_1_s3 * m.z_integral,
                 g_.az_min_m_s2, g_.az_max_m_s2);
  const double ay = g_.kp_y_1_s2 * (target.y_m() - p_W.y()) - g_.kd_y_1_s * v_W.y();
  const double ax = g_.kv_1_s * (target.speed_m_s() - v_W.x());
  const Vector3d a_W(ax, ay, az);

  // Attitude reference: roll tilts the force toward +y for negative roll (FLU, pitch nose-down +).
  const double roll_ref = std::clamp(-std::atan(ay / g), -g_.roll_ref_max_rad, g_.roll_ref_max_rad);
  const double pitch_ref = std::clamp(g_.pitch_ref_rad.At(tilt) - g_.kz_pitch_rad.At(tilt) * az / g,
                                      -g_.pitch_ref_max_rad, g_.pitch_ref_max_rad);
  const auto qr = sim::QuaternionFromEuler(roll_ref, pitch_ref, 0.0);
  const Eigen::Quaterniond q_ref(qr[0], qr[1], qr[2], qr[3]);
  const Eigen::Quaterniond q_err = q_WB.conjugate() * q_ref;  // rotation from B to the reference
  const Vector3d e_B = (q_err.w() >= 0 ? 2.0 : -2.0) * q_err.vec();

  // Cascaded attitude loop.
  const Vector3d kp_angle(g_.kp_roll.At(tilt), g_.kp_pitch.At(tilt), g_.kp_yaw.At(tilt));
  const Vector3d kp_rate(g_.kp_rate_rp_1_s, g_.kp_rate_rp_1_s, g_.kp_rate_yaw_1_s);
  Vector3d alpha;
  for (int k = 0; k < 3; ++k) {
    const double w_ref =
        std::clamp(kp_angle[k] * e_B[k], -g_.rate_ref_max_rad_s, g_.rate_ref_max_rad_s);
    const double ew = w_ref - w_B[k];
    m.rate_integral[k] = std::clamp(m.rate_integral[k] + ew * dt, -g_.rate_integral_max_rad_s,
                                    g_.rate_integral_max_rad_s);
    alpha[k] = kp_rate[k] * ew + g_.ki_rate_1_s2 * m.rate_integral[k];
  }

  // Wrench: Eq. 1 solved for the rotor part, aerodynamics of the current state as feedforward.
  const sim::Wrench<double> aero =
      sim::AeroWrench(p_, v_B.x() - (R_WB.transpose() * p_.wind_W_m_s).x(),
                      v_B.y() - (R_WB.transpose() * p_.wind_W_m_s).y(),
                      v_B.z() - (R_WB.transpose() * p_.wind_W_m_s).z(), w_B.x(), w_B.y(), w_B.z());
  const Vector3d f_aero_B(aero.force_B.x, aero.force_B.y, aero.force_B.z);
  const Vector3d m_aero_B(aero.moment_B.x, aero.moment_B.y, aero.moment_B.z);
  const Vector3d f_B = p_.mass_kg * R_WB.transpose() * (a_W + Vector3d(0, 0, g)) - f_aero_B;
  const Eigen::Matrix3d& J = p_.inertia_kg_m2;
  const Vector3d m_B = J * alpha + w_B.cross(J * w_B) - m_aero_B;

  WrenchRequest req;
  req.fx_n = f_B.x();
  req.fz_n = f_B.z();
  req.mx_nm = m_B.x();
  req.my_nm = m_B.y();
  req.mz_nm = m_B.z();
  req.w_fx = g_.w_fx.At(tilt);
  req.w_fz = g_.w_fz;
  const Allocation alloc = Allocate(p_, tilt, req);

  std::array<double, sim::kActDim> action;
  for (int k = 0; k < sim::kActDim; ++k) {
    action[k] = std::clamp(2.0 * alloc.thrust_n[k] / p_.max_thrust_n - 1.0, -1.0, 1.0);
  }
  return action;
}

}  // namespace truav::control
