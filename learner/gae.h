// Generalised advantage estimation (Schulman et al. 2016), the variance-reduced form of the
// paper's advantage (Eq. 8), over one segment that keeps crashes and time limits apart.
#pragma once

#include <cstdint>

namespace truav::learner {

// One segment of T steps. values[t] = V(s_t); truncation_value[t] = V(final observation of the
// episode) is read only where truncated[t]; last_value = V(s_T), the observation after the last
// step, read only when step T-1 did not end an episode. For each t:
//   next_t  = 0 if terminated[t] (a crash has no future),
//             truncation_value[t] if truncated[t] (cut by the step limit: bootstrap),
//             values[t+1] (or last_value at t = T-1) otherwise
//   delta_t = r_t + gamma next_t - V(s_t)
//   A_t     = delta_t + gamma lambda (1 - done_t) A_{t+1},  done = terminated or truncated,
//             A_T = 0
//   R_t     = A_t + V(s_t)  (the value target)
// terminated wins when both flags are set. Writes advantages[0, T) and returns[0, T).
void Gae(int T, double gamma, double lambda, const double* rewards, const double* values,
         const uint8_t* terminated, const uint8_t* truncated, const double* truncation_value,
         double last_value, double* advantages, double* returns);

}  // namespace truav::learner
