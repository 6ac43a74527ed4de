// truav-eval's controllers including trained policies: `--policy FILE` loads a policy file
// (learner/checkpoint.h) or the policy inside a learner checkpoint; other names go to the
// classical controllers of common/eval.
#pragma once

#include <memory>

#include "common/eval/cli.h"

namespace truav::learner {

// An eval::ControllerFactory. For a policy: an error naming the file and why it was refused
// (both as a policy file and as a learner checkpoint) when it is neither.
StatusOr<std::unique_ptr<control::Controller>> MakeEvalController(const eval::EvalArgs& args,
                                                                  const sim::SimParams& params,
                                                                  int num_envs);

}  // namespace truav::learner
