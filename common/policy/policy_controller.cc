#include "common/policy/policy_controller.h"

#include <utility>

namespace truav::policy {

static_assert(kObsDim == sim::kObsDim && kActDim == sim::kActDim,
              "the policy acts on the environment's observation and action");

PolicyController::PolicyController(Policy policy, std::string name)
    : policy_(std::move(policy)), name_(std::move(name)) {}

void PolicyController::Act(const sim::BatchEnv& env, double* actions) {
  policy_.Mean(env.observations(), env.num_envs(), actions);
}

}  // namespace truav::policy
