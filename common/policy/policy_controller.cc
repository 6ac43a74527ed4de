#include "common/policy/policy_controller.h"

#include <utility>

namespace truav::policy {

PolicyController::PolicyController(Policy policy, std::string name)
    : policy_(std::move(policy)), name_(std::move(name)) {}

void PolicyController::Act(const sim::BatchEnv& env, double* actions) {
  policy_.Mean(env.observations(), env.num_envs(), actions);
}

}  // namespace truav::policy
