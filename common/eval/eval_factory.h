// truav-eval's controllers including trained policies: `--policy FILE` loads a policy file
// (common/policy/policy_file.h) or the policy inside a learner checkpoint; other names go to the
// classical controllers of common/eval.
#pragma once

#include <memory>

#include "common/eval/cli.h"

namespace truav::eval {

// A ControllerFactory. For a policy: an error starting "--policy: " that names the file and
// what is wrong with it.
StatusOr<std::unique_ptr<control::Controller>> MakeEvalController(
    const EvalArgs& args, const sim::SimParams& params, const config::ControlConfig& control,
    int num_envs);

}  // namespace truav::eval
