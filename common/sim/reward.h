// Eq. 11: the reward of one step, with each term reported separately.
#pragma once

#include <array>

#include "common/sim/dynamics.h"

namespace truav::sim {

enum RewardTerm : int {
  kRewardSurvival = 0,  // d
  kRewardPosition,      // c_p ||(y, z) - target||^2
  kRewardForward,       // c_vx min(vx_W, v_max)
  kRewardVelocityYZ,    // c_vyz ||(vy_W, vz_W)||^2
  kRewardAttitude,      // f(i_t) c_psi ||(roll, pitch, yaw)||^2
  kRewardRates,         // c_omega ||(p, q, r)||^2
  kRewardAction,        // c_a ||a_t||^2
  kRewardActionChange,  // c_da ||a_t - a_{t-1}||^2  (0 for the standard variant)
  kRewardTerms
};

const char* RewardTermName(int term);

// Everything Eq. 11 looks at, after the step.
template <class T>
struct RewardInput {
  T y, z;                 // position (m)
  T vx_W, vy_W, vz_W;     // world velocity (m/s)
  Vec3<T> euler;          // (rad)
  T p, q, r;              // body rates (rad/s)
  T tilt;                 // i_t (rad)
  std::array<T, 4> action, prev_action;  // in [-1, 1]
};

// Squared norms throughout (MODEL.md). f(i_t) = 1 + 0.5 i_t / pi for REWARD_PROPOSED, 1 for
// REWARD_STANDARD, which also drops the c_da term.
template <class T>
std::array<T, kRewardTerms> RewardTerms(const config::Reward& c, const config::Target& target,
                                        const RewardInput<T>& in) {
  const bool proposed = c.variant() == config::REWARD_PROPOSED;
  std::array<T, kRewardTerms> t;
  const T dy = in.y - target.y_m(), dz = in.z - target.z_m();
  t[kRewardSurvival] = Broadcast(c.d(), in.y);
  t[kRewardPosition] = c.c_p() * (dy * dy + dz * dz);
  t[kRewardForward] = c.c_vx() * Min(in.vx_W, target.speed_m_s());
  t[kRewardVelocityYZ] = c.c_vyz() * (in.vy_W * in.vy_W + in.vz_W * in.vz_W);
  const T f = proposed ? T(1.0 + 0.5 * in.tilt / kPi) : Broadcast(1.0, in.y);
  const Vec3<T>& e = in.euler;
  t[kRewardAttitude] = f * c.c_psi() * (e.x * e.x + e.y * e.y + e.z * e.z);
  t[kRewardRates] = c.c_omega() * (in.p * in.p + in.q * in.q + in.r * in.r);
  T a2 = Broadcast(0.0, in.y), da2 = Broadcast(0.0, in.y);
  for (int i = 0; i < 4; ++i) {
    a2 = a2 + in.action[i] * in.action[i];
    const T d = in.action[i] - in.prev_action[i];
    da2 = da2 + d * d;
  }
  t[kRewardAction] = c.c_a() * a2;
  t[kRewardActionChange] = proposed ? T(c.c_da() * da2) : Broadcast(0.0, in.y);
  return t;
}

}  // namespace truav::sim
