#include "learner/eval_factory.h"

#include "learner/checkpoint.h"
#include "learner/policy_controller.h"

namespace truav::learner {

StatusOr<std::unique_ptr<control::Controller>> MakeEvalController(const eval::EvalArgs& args,
                                                                  const sim::SimParams& params,
                                                                  int num_envs) {
  if (args.controller != "policy") return eval::MakeController(args, params, num_envs);
  const std::string name = "policy " + args.policy_path;
  StatusOr<Policy> policy = LoadPolicy(args.policy_path);
  if (policy.ok()) {
    return std::unique_ptr<control::Controller>(
        std::make_unique<PolicyController>(std::move(policy).value(), name));
  }
  StatusOr<Learner> learner = LoadLearner(args.policy_path);
  if (learner.ok()) {
    return std::unique_ptr<control::Controller>(
        std::make_unique<PolicyController>(learner.value().policy(), name));
  }
  return Status::Error("--policy: refused as a policy file (" + policy.message() +
                       ") and as a learner checkpoint (" + learner.message() + ")");
}

}  // namespace truav::learner
