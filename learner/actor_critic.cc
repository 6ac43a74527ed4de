#include "learner/actor_critic.h"

namespace truav::learner {

ActorCriticLayout::ActorCriticLayout(policy::MlpShape policy_shape, policy::MlpShape value_shape)
    : policy(std::move(policy_shape)), value(std::move(value_shape)) {
  log_std_offset = policy.num_params();
  value_offset = log_std_offset + policy::kActDim;
  num_params = value_offset + value.num_params();
}

ActorCriticLayout ActorCriticLayout::FromConfig(const config::LearnConfig& c) {
  return ActorCriticLayout(policy::MlpShape::Make(policy::kObsDim, c.policy_net().hidden_width(),
                                                  c.policy_net().hidden_layers(), policy::kActDim),
                           policy::MlpShape::Make(policy::kObsDim, c.value_net().hidden_width(),
                                                  c.value_net().hidden_layers(), 1));
}

}  // namespace truav::learner
