#include "common/eval/eval_factory.h"

#include "common/policy/policy_controller.h"
#include "common/policy/policy_file.h"

namespace truav::eval {

StatusOr<std::unique_ptr<control::Controller>> MakeEvalController(
    const EvalArgs& args, const sim::SimParams& params, const config::ControlConfig& control,
    int num_envs) {
  if (args.controller != "policy") return MakeController(args, params, control, num_envs);
  const std::string name = "policy " + args.policy_path;
  StatusOr<policy::Policy> policy = policy::LoadAnyPolicy(args.policy_path);
  if (!policy.ok()) return policy.status().WithPrefix("--policy");
  return std::unique_ptr<control::Controller>(
      std::make_unique<policy::PolicyController>(std::move(policy).value(), name));
}

}  // namespace truav::eval
