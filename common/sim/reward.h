// Eq. 11: the reward of one step, with each term reported separately.
#pragma once

#include <array>

#include "common/sim/dynamics.h"
#include "common/sim/success.h"

namespace truav::sim {

enum RewardTerm : int {
  kRewardSurvival = 0,  // d
  kRewardPosition,      // c_p ||(y, z) - target||^2
  kRewardForward,       // c_vx min(vx_W, v_max)
  kRewardVelocityYZ,    // c_vyz ||(vy_W, vz_W)||^2
  kRewardAttitude,      // f(i_t) c_psi ||(roll, pitch, yaw)||^2
  kRewardRates,         // c_omega ||(p, q, r)||^2
  kRewardAction,        // c_a ||u_t||^2, u = (a + 1) / 2 the throttle
  kRewardActionChange,  // c_da ||u_t - u_{t-1}||^2  (0 for the standard variant)
  kRewardPositionHold,  // k_position exp(-(||(y, z) - target|| / scale)^2)   (REWARD_TRUAV only)
  kRewardSpeedHold,     // k_speed exp(-((vx_W - v_max) / scale)^2)         (REWARD_TRUAV only)
  kRewardAttitudeHold,  // k_attitude exp(-(||euler|| / scale)^2)           (REWARD_TRUAV only)
  kRewardTransitionSuccess,  // k_transition_success once, at the step that ends the transition
                             // (sim.episode.max_steps), if sim.success holds  (REWARD_TRUAV only)
  kRewardTerms
};

const char* RewardTermName(int term);

// Everything Eq. 11 looks at, after the step.
template <class T>
struct RewardInput {
  T y, z;                                // position (m)
  T vx_W, vy_W, vz_W;                    // world velocity (m/s)
  Vec3<T> euler;                         // (rad)
  T p, q, r;                             // body rates (rad/s)
  T tilt;                                // i_t (rad)
  std::array<T, 4> action, prev_action;  // network outputs after clipping, in [-1, 1]
  // 1 at the step that ends the evaluation episode (step sim.episode.max_steps: the end of the
  // transition, where sim.success is judged), else 0. Training episodes may go on past it. Read
  // only when k_transition_success is not 0.
  T transition_end;
};

// Squared norms throughout (docs/model.md). f(i_t) = 1 + 0.5 i_t / pi for REWARD_PROPOSED and
// REWARD_TRUAV, 1 for REWARD_STANDARD, which also drops the c_da term. The action terms see the
// throttle u = (a + 1) / 2 in [0, 1]^4 (u = 0 is no thrust), not the raw a. The hold terms are
// REWARD_TRUAV's own and 0 for the other variants.
template <class T>
std::array<T, kRewardTerms> RewardTerms(const config::Reward& c, const config::Target& target,
                                        const config::Success& success, const RewardInput<T>& in) {
  const bool standard = c.variant() == config::REWARD_STANDARD;
  const bool truav = c.variant() == config::REWARD_TRUAV;
  std::array<T, kRewardTerms> t;
  const T zero = Broadcast(0.0, in.y);
  const T dy = in.y - target.y_m(), dz = in.z - target.z_m();
  const T dp2 = dy * dy + dz * dz;
  t[kRewardSurvival] = Broadcast(c.d(), in.y);
  t[kRewardPosition] = c.c_p() * dp2;
  t[kRewardForward] = c.c_vx() * Min(in.vx_W, target.speed_m_s());
  t[kRewardVelocityYZ] = c.c_vyz() * (in.vy_W * in.vy_W + in.vz_W * in.vz_W);
  const T f = standard ? Broadcast(1.0, in.y) : T(1.0 + 0.5 * in.tilt / kPi);
  const Vec3<T>& e = in.euler;
  const T e2 = e.x * e.x + e.y * e.y + e.z * e.z;
  t[kRewardAttitude] = f * c.c_psi() * e2;
  t[kRewardRates] = c.c_omega() * (in.p * in.p + in.q * in.q + in.r * in.r);
  T u2 = zero, du2 = zero;
  for (int i = 0; i < 4; ++i) {
    const T u = (in.action[i] + 1.0) * 0.5;
    u2 = u2 + u * u;
    const T du = (in.action[i] - in.prev_action[i]) * 0.5;  // u_t - u_{t-1}
    du2 = du2 + du * du;
  }
  t[kRewardAction] = c.c_a() * u2;
  t[kRewardActionChange] = standard ? zero : T(c.c_da() * du2);
  if (truav) {
    const double sp = c.position_scale_m(), sv = c.speed_scale_m_s(), sa = c.attitude_scale_rad();
    const T dv = in.vx_W - target.speed_m_s();
    t[kRewardPositionHold] = c.k_position() * Exp(dp2 * (-1.0 / (sp * sp)));
    t[kRewardSpeedHold] = c.k_speed() * Exp(dv * dv * (-1.0 / (sv * sv)));
    t[kRewardAttitudeHold] = c.k_attitude() * Exp(e2 * (-1.0 / (sa * sa)));
    // Paid only at the end of the transition, and only when it is configured (the success
    // check is skipped on the hot path otherwise).
    t[kRewardTransitionSuccess] = zero;
    if (c.k_transition_success() != 0) {
      const T miss = MissedSuccessBounds(success, target, e, in.y, in.z, in.vx_W).any();
      t[kRewardTransitionSuccess] = c.k_transition_success() * in.transition_end * (1.0 - miss);
    }
  } else {
    t[kRewardPositionHold] = zero;
    t[kRewardSpeedHold] = zero;
    t[kRewardAttitudeHold] = zero;
    t[kRewardTransitionSuccess] = zero;
  }
  return t;
}

}  // namespace truav::sim
