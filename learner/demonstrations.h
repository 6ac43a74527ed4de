// Episodes flown by a controller, as the learner's warm start by imitation consumes them
// (learner/imitation.h, Learner::Imitate).
#pragma once

#include <vector>

namespace truav::learner {

// Episodes flown by a controller, one row per step taken (episode after episode): the observation
// the controller acted on, its action and the discounted return from that step to the episode's
// end (no bootstrap past a truncation).
struct Demonstrations {
  std::vector<double> obs;      // rows x kObsDim, raw
  std::vector<double> actions;  // rows x kActDim, in [-1, 1]
  std::vector<double> returns;  // rows
  std::vector<int> lengths;     // rows of each episode, in order
  int episodes = 0;
  int survived = 0;  // episodes that reached the step limit alive
  int rows() const { return static_cast<int>(returns.size()); }
};

// What Learner::Imitate did.
struct ImitationStats {
  int rows = 0;
  int gradient_steps = 0;
  double action_mse_before = 0;  // mean over rows and actions of (mu - a)^2
  double action_mse_after = 0;
  double value_loss_before = 0;  // mean 0.5 (V - R)^2
  double value_loss_after = 0;
};

}  // namespace truav::learner
