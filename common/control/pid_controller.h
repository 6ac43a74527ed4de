// The classical baseline: cascaded PID attitude, altitude, lateral and forward-speed loops,
// scheduled on the tilt angle, with a model-based aerodynamic feedforward (AeroWrench of the
// current state) and attitude-priority allocation through A(i_t) (allocation.h).
//
//   outer, world frame:  a_des = (kv (v_ref - vx),  kp_y (y_ref - y) - kd_y vy,
//                                 kp_z (z_ref - z) - kd_z vz + ki_z integral)
//   attitude reference:  roll from the lateral acceleration (phi = -atan(a_y / g)), pitch from
//                        the tilt schedule (nose-up lift aid mid-transition), yaw 0
//   attitude, cascaded:  w_ref = Kp_angle e_B (quaternion error in B),
//                        alpha_des = Kp_rate (w_ref - w) + Ki_rate integral(w_ref - w)
//   wrench:              F_B = m R^T (a_des + g e_z) - F_aero_B,
//                        M_B = J alpha_des + w x J w - M_aero_B
//   allocation:          moments first, then F by weights (w_fx, w_fz) scheduled on the tilt.
#pragma once

#include <array>
#include <vector>

#include "common/control/controller.h"

namespace truav::control {

// A gain scheduled on the tilt angle: piecewise linear through its values at 0, 30, 60 and
// 90 deg of tilt.
struct Scheduled {
  std::array<double, 4> at_0_30_60_90_deg{};
  double At(double tilt_rad) const;
};

// Every gain and limit of the baseline; the defaults are the tuned values (configs/paper.pbtxt,
// linear schedule; tuned on 1000 random starts of seed 1, reported on seed 0). Units in the
// comments; angles in rad. Attitude bandwidth ~6 rad/s sits under the 0.033 s motor lag.
struct PidGains {
  // Attitude, outer angle loop (1/s) per body axis: rate reference = kp_angle * angle error.
  // Yaw authority in hover is tiny (reaction torque k only) and grows with the tilt (ly sin i of
  // the front pair), so the yaw loop is scheduled up with the tilt.
  Scheduled kp_roll{{6.0, 6.0, 6.0, 6.0}}, kp_pitch{{6.0, 6.0, 6.0, 6.0}};
  Scheduled kp_yaw{{0.3, 1.0, 2.0, 3.0}};
  // Attitude, inner rate loop: angular acceleration = kp_rate (w_ref - w) + ki_rate integral.
  double kp_rate_rp_1_s = 18.0;          // roll and pitch (1/s)
  double kp_rate_yaw_1_s = 6.0;          // yaw (1/s)
  double ki_rate_1_s2 = 10.0;            // all axes (1/s^2)
  double rate_integral_max_rad_s = 0.5;  // anti-windup clamp of each rate integral (rad/s * s / s)
  double rate_ref_max_rad_s = 3.0;       // clamp of the rate reference (rad/s)
  // Altitude (world z): acceleration command (m/s^2).
  double kp_z_1_s2 = 4.0, kd_z_1_s = 6.0, ki_z_1_s3 = 1.0;
  double z_integral_max_m_s = 2.0;  // anti-windup clamp of the altitude integral (m s)
  // Clamp of the vertical acceleration command (m/s^2). The motors give at most 0.2 g upward in
  // hover; an asymmetric clamp (-2, 3) was tried and lost 2 % success, so it stays symmetric.
  double az_min_m_s2 = -5.0, az_max_m_s2 = 5.0;
  // Lateral (world y) to roll reference.
  double kp_y_1_s2 = 1.0, kd_y_1_s = 1.5;
  double roll_ref_max_rad = 0.25;
  // Forward speed (world x): ax = kv (v_ref - vx); v_ref = config target speed.
  double kv_1_s = 1.0;
  // Pitch reference (nose-up negative) as a function of tilt: lift aid mid-transition ...
  Scheduled pitch_ref_rad{{0.0, 0.0, -0.05, 0.0}};
  // ... plus altitude held through the wing once it flies: pitch_ref -= kz_pitch * a_z / g.
  Scheduled kz_pitch_rad{{0.0, 0.0, 0.1, 0.1}};
  double pitch_ref_max_rad = 0.12;  // clamp of |pitch_ref| (nose-up below wing stall)
  // Weights of the force request in the allocation (w_fz for collective, w_fx for forward).
  Scheduled w_fx{{0.02, 0.02, 0.05, 1.0}};
  double w_fz = 1.0;
};

class PidController final : public Controller {
 public:
  // `params` is copied; num_envs must equal the num_envs of the env passed to Act.
  PidController(const sim::SimParams& params, const PidGains& gains, int num_envs);

  std::string name() const override { return "pid"; }
  void Reset(int i) override;
  void Act(const sim::BatchEnv& env, double* actions) override;

  // The action of one instance for state x at time t_s; advances its integrators by dt.
  std::array<double, sim::kActDim> ActOne(int i, const sim::State<double>& x, double t_s);

 private:
  struct Memory {
    double z_integral = 0;
    std::array<double, 3> rate_integral{};
  };
  sim::SimParams p_;
  PidGains g_;
  std::vector<Memory> mem_;
};

}  // namespace truav::control
