// Where the policy network, the log-std and the value network sit in the learner's one flat
// parameter vector: [policy MLP | log_std (kActDim) | value MLP]. Adam, gradient clipping and
// the gradient checks all work on this vector.
#pragma once

#include "common/policy/dims.h"
#include "common/policy/mlp.h"
#include "truav/learn.pb.h"

namespace truav::learner {

struct ActorCriticLayout {
  policy::MlpShape policy;  // policy::kObsDim -> ... -> policy::kActDim (action means)
  policy::MlpShape value;   // policy::kObsDim -> ... -> 1
  int log_std_offset = 0;
  int value_offset = 0;
  int num_params = 0;

  ActorCriticLayout() = default;
  ActorCriticLayout(policy::MlpShape policy_shape, policy::MlpShape value_shape);
  // The shapes a LearnConfig asks for.
  static ActorCriticLayout FromConfig(const config::LearnConfig& c);
};

}  // namespace truav::learner
