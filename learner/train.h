// The training loop, the one every run trains through (truav-learner over DDS, the in-process
// learning test, the loop tests): collect a batch from an ExperienceSource, update, publish the
// new policy, record the iteration (RunRecorder), checkpoint; check the success criterion every
// so often; until a stop rule, the criterion or a stop request.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/dds/messages.h"
#include "common/dds/transport.h"
#include "learner/criterion.h"
#include "learner/experience_source.h"
#include "learner/learner.h"

namespace truav::learner {

struct TrainOptions {
  std::string run_dir;        // must exist; checkpoint.bin, metrics.csv, ... (RunRecorder)
  int checkpoint_every = 10;  // iterations; 0 = only the final checkpoint
  int keep_policy_every = 0;  // iterations; 0 = keep no policy snapshots (PolicySnapshotPath)
  // Stop rules (0 = unlimited); iterations and env steps absolute, wall time of this call.
  int64_t max_iterations = 0;
  int64_t max_env_steps = 0;
  double max_wall_time_s = 0;
  // Append (iteration, actor_id, env_instance, seq, policy_version, incarnation) of every segment
  // used to <run-dir>/segments.csv, to audit that none is used twice or beyond the lag bound.
  bool record_segments = false;
  // Stop at a success criterion (dist.stop_at_criterion): check the current policy every
  // criterion_every iterations (0 = never); null = no check. The policy that met it, or else
  // the best completed check's, is <run-dir>/policy.bin; criterion.json says which.
  std::shared_ptr<const CriterionCheck> criterion;
  int criterion_every = 0;
  const dds::Clock* clock = nullptr;  // nullptr = SystemClock
};

// Trains `learner` on `source` until a stop rule, the criterion or *stop, then saves the final
// checkpoint (<run-dir>/checkpoint.bin). on_iteration (may be empty) sees each iteration's
// metrics, as recorded. Ok at a stop rule, the criterion or a stop request; an error for a
// source that fails, a file that cannot be written or a failed update (the checkpoint of the
// last good state is still attempted).
Status Train(ExperienceSource& source, Learner& learner, const TrainOptions& options,
             const std::atomic<bool>& stop,
             const std::function<void(const dds::LearnerMetrics&)>& on_iteration = {});

// <run-dir>/checkpoint.bin.
std::string CheckpointPath(const std::string& run_dir);

// <run-dir>/policies/policy-NNNNNNN.bin, the policy kept at `iteration` (7 digits, zero-padded).
std::string PolicySnapshotPath(const std::string& run_dir, int64_t iteration);

}  // namespace truav::learner
