// The learner process's loop (truav-learner): gather a batch from the actors, update, broadcast
// the new weights, publish and record metrics, checkpoint; until a stop condition or a stop
// signal. The transport reaches it through dds::Sink/Source, so it runs over DDS (main.cc) or
// InMemoryChannel (tests).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/dds/messages.h"
#include "common/dds/transport.h"
#include "common/status.h"
#include "learner/criterion.h"
#include "learner/dds_experience_source.h"
#include "learner/learner.h"
#include "truav/config.pb.h"

namespace truav::learner {

struct LearnerProcessOptions {
  std::string run_dir;  // must exist; holds checkpoint.bin, metrics.csv (segments.csv)
  GatherOptions gather;
  int checkpoint_every = 10;  // iterations
  int keep_policy_every = 0;  // iterations; 0 = keep no policy snapshots (PolicySnapshotPath)
  // Stop conditions (0 = unlimited); iterations and env steps absolute, wall time of this call.
  int64_t max_iterations = 0;
  int64_t max_env_steps = 0;
  double max_wall_time_s = 0;
  double actor_timeout_s = 10;  // an actor not heard from for this long is not alive
  // Append (iteration, actor_id, env_instance, seq, policy_version, incarnation) of every segment
  // used to <run-dir>/segments.csv, to audit that none is used twice or beyond the lag bound.
  bool record_segments = false;
  // Stop at a success criterion (dist.stop_at_criterion): check the current policy every
  // criterion_every iterations (0 = never); null = no check.
  std::shared_ptr<const CriterionCheck> criterion;
  int criterion_every = 0;
};

// The options of a run config's learn and dist sections, for run_dir; the criterion check also
// needs the sim section (without it, or with dist.stop_at_criterion.every_iterations 0, there is
// none).
LearnerProcessOptions OptionsFromConfig(const config::RunConfig& config,
                                        const std::string& run_dir);

struct LearnerIo {
  dds::Source<dds::Segment>* segments = nullptr;
  dds::Sink<dds::PolicyWeights>* weights = nullptr;
  dds::Sink<dds::LearnerMetrics>* metrics = nullptr;
  dds::Source<dds::ActorStatus>* status = nullptr;  // optional: actors alive also from segments
  // Total time spent inside the transport so far (ns), e.g. the sum of the DDS entities'
  // stats().busy_ns; empty = 0 (no DDS).
  std::function<int64_t()> transport_busy_ns;
  // Samples the transport's validation dropped so far (Subscriber::rejected_total); empty = 0.
  std::function<uint64_t()> segments_invalid, status_invalid;
  const dds::Clock* clock = nullptr;  // nullptr = SystemClock
};

// An exclusive lock (flock) on <run-dir>/learner.lock, held while the object lives: one learner
// writes a run directory at a time. The file holds the holder's pid.
class RunDirLock {
 public:
  // Refuses a directory another process holds, naming that process's pid.
  static StatusOr<RunDirLock> Acquire(const std::string& run_dir);
  RunDirLock(RunDirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunDirLock& operator=(RunDirLock&&) = delete;
  RunDirLock(const RunDirLock&) = delete;
  ~RunDirLock();

 private:
  explicit RunDirLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// <run-dir>/checkpoint.bin.
std::string CheckpointPath(const std::string& run_dir);

// <run-dir>/policies/policy-NNNNNNN.bin, the policy kept at `iteration` (7 digits, zero-padded).
std::string PolicySnapshotPath(const std::string& run_dir, int64_t iteration);

// Refuses the learn options the distributed learner cannot honour: learn.scale_rewards (a batch
// from actors comes in arrival order, not stream by stream). OpenLearner and RunLearner call it.
Status RefuseOverDds(const config::LearnConfig& learn);

// The learner a run starts with: with resume, the one in <run-dir>/checkpoint.bin (which must
// exist, load without error and match config.learn's networks; it is never modified on error);
// without, a new one from config.learn, refusing a run dir that already has a checkpoint. With
// `init_from` (a learner checkpoint; only without resume) the new learner is a warm start from
// it (Learner::WarmStart). Refuses what RefuseOverDds refuses.
StatusOr<learner::Learner> OpenLearner(const config::RunConfig& config, const std::string& run_dir,
                                       bool resume, const std::string& init_from = "");

// Runs the loop with `learner` (publishing its current weights first) until a stop condition
// (including the criterion, which also writes <run-dir>/criterion.json and policy.bin) or *stop,
// then saves the final checkpoint. Ok at a stop condition or a stop request; an error for
// a transport failure, a file that cannot be written or a failed update (a checkpoint of the
// last good state is still attempted).
Status RunLearner(learner::Learner& learner, const LearnerProcessOptions& options,
                  const LearnerIo& io, const std::atomic<bool>& stop);

}  // namespace truav::learner
