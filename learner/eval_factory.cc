#include "learner/eval_factory.h"

#include "learner/checkpoint.h"
#include "learner/policy_controller.h"

namespace truav::learner {

StatusOr<std::unique_ptr<control::Controller>> MakeEvalController(const eval::EvalArgs& args,
                                                                  const sim::SimParams& params,
                                                                  int num_envs) {
  if (args.controller != "policy") return eval::MakeController(args, params, num_envs);
  const std::string name = "policy " + args.policy_path;
  StatusOr<Policy> policy = LoadAnyPolicy(args.policy_path);
  if (!policy.ok()) return policy.status();
  return std::unique_ptr<control::Controller>(
      std::make_unique<PolicyController>(std::move(policy).value(), name));
}

}  // namespace truav::learner
