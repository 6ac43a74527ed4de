// A trained policy as a control::Controller, for evaluation: the deterministic mode (the action
// means), from the observations of Eq. 10 only, with the policy's frozen normaliser.
#pragma once

#include <string>
#include <vector>

#include "common/control/controller.h"
#include "common/policy/policy.h"

namespace truav::policy {

class PolicyController : public control::Controller {
 public:
  // `name` is what summaries call it, e.g. "ppo".
  PolicyController(Policy policy, std::string name);

  std::string name() const override { return name_; }
  void Reset(int) override {}  // the policy is memoryless
  void Act(const sim::BatchEnv& env, double* actions) override;

  const Policy& policy() const { return policy_; }

 private:
  Policy policy_;
  std::string name_;
};

}  // namespace truav::policy
