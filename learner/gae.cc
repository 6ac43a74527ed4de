#include "learner/gae.h"

namespace truav::learner {

void Gae(int T, double gamma, double lambda, const double* rewards, const double* values,
         const uint8_t* terminated, const uint8_t* truncated, const double* truncation_value,
         double last_value, double* advantages, double* returns) {
  double next_advantage = 0;  // A_{t+1}
  for (int t = T - 1; t >= 0; --t) {
    double next_value;
    bool done = true;
    if (terminated[t]) {
      next_value = 0;
    } else if (truncated[t]) {
      next_value = truncation_value[t];
    } else {
      next_value = t + 1 < T ? values[t + 1] : last_value;
      done = false;
    }
    const double delta = rewards[t] + gamma * next_value - values[t];
    const double a = delta + (done ? 0.0 : gamma * lambda * next_advantage);
    advantages[t] = a;
    returns[t] = a + values[t];
    next_advantage = a;
  }
}

}  // namespace truav::learner
