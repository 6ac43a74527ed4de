// The learner process (truav-learner): its options from the run config, its run directory
// (lock, checkpoint), and the training loop (train.h) over the actors (actors_source.h). The
// transport reaches it through dds::Sink/Source, so it runs over DDS (main.cc) or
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
#include "learner/actors_source.h"
#include "learner/dds_experience_source.h"
#include "learner/learner.h"
#include "learner/train.h"
#include "truav/config.pb.h"

namespace truav::learner {

struct LearnerProcessOptions {
  TrainOptions train;  // run_dir must exist; holds checkpoint.bin, metrics.csv (segments.csv)
  GatherOptions gather;
  double actor_timeout_s = 10;  // an actor not heard from for this long is not alive
};

// The options of a run config's learn and dist sections, for run_dir; the criterion check also
// needs the sim section (without it, or with dist.stop_at_criterion.every_iterations 0, there is
// none).
LearnerProcessOptions OptionsFromConfig(const config::RunConfig& config,
                                        const std::string& run_dir);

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

// Refuses the learn options the distributed learner cannot honour: learn.scale_rewards (a batch
// from actors comes in arrival order, not stream by stream). OpenLearner and RunLearner call it.
Status RefuseOverDds(const config::LearnConfig& learn);

// The learner a run starts with: with resume, the one in <run-dir>/checkpoint.bin (which must
// exist, load without error and match config.learn's networks; it is never modified on error);
// without, a new one from config.learn, refusing a run dir that already has a checkpoint. With
// `init_from` (a learner checkpoint; only without resume) the new learner is a warm start from
// it (Learner::WarmStart). Refuses what RefuseOverDds refuses, and learn.imitation_episodes > 0
// with `init_from` or without a sim section.
StatusOr<learner::Learner> OpenLearner(const config::RunConfig& config, const std::string& run_dir,
                                       bool resume, const std::string& init_from = "");

// The warm start by imitation of a new run (learn.imitation_episodes > 0, neither resume nor
// init_from; learner/imitation.h) on the learner OpenLearner gave; nothing otherwise.
Status WarmStartNewRun(const config::RunConfig& config, bool resume, const std::string& init_from,
                       Learner* learner);

// Trains `learner` on the actors of `io` (ActorsSource) through the training loop (Train,
// publishing its current weights first) until a stop rule, the criterion or *stop, then saves
// the final checkpoint. Ok at a stop rule, the criterion or a stop request; an error for what
// RefuseOverDds refuses, a transport failure, a file that cannot be written or a failed update
// (a checkpoint of the last good state is still attempted).
Status RunLearner(learner::Learner& learner, const LearnerProcessOptions& options,
                  const LearnerIo& io, const std::atomic<bool>& stop);

}  // namespace truav::learner
