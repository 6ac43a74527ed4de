// The sizes where the learner meets the environment: the policy's input is the observation of
// Eq. 10 and its output the four throttles.
#pragma once

#include "common/sim/batch_env.h"

namespace truav::policy {

inline constexpr int kObsDim = 12;  // (y, z, u, v, w, phi, theta, psi, p, q, r, i_t), Eq. 10
inline constexpr int kActDim = 4;   // a_1..a_4 (paper 3.2)
static_assert(kObsDim == sim::kObsDim, "policy input must be the simulator's observation");
static_assert(kActDim == sim::kActDim, "policy output must be the simulator's action");

}  // namespace truav::policy
