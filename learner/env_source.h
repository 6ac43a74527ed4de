// ExperienceSource over an in-process sim::BatchEnv: num_envs environments, each a segment of
// `steps` consecutive steps per Collect (segment s continues environment s across calls, as the
// reward scaler expects). Episodes auto-reset inside segments. The rollout is policy::Rollout, the
// actor's.
#pragma once

#include <vector>

#include "common/policy/rollout.h"
#include "common/sim/batch_env.h"
#include "learner/experience_source.h"

namespace truav::learner {

class EnvSource : public ExperienceSource {
 public:
  // Environments seeded with env_seed (initial states), actions sampled with action_seed.
  EnvSource(const sim::SimParams& params, int num_envs, int steps, uint64_t env_seed,
            uint64_t action_seed, const sim::HardStartOptions& hard_starts = {},
            const sim::StartCurriculum& curriculum = {});

  // Always ok.
  Status Collect(const policy::Policy& policy, SegmentBatch* out) override;

 private:
  sim::BatchEnv env_;
  int steps_;
  sim::StartCurriculum curriculum_;
  policy::Rollout rollout_;
  policy::Policy acting_;
};

}  // namespace truav::learner
