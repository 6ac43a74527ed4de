#include "learner/learner_process.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/sim/params.h"
#include "learner/checkpoint.h"
#include "learner/imitation.h"

namespace truav::learner {

LearnerProcessOptions OptionsFromConfig(const config::RunConfig& config,
                                        const std::string& run_dir) {
  const config::DistConfig& d = config.dist();
  LearnerProcessOptions o;
  o.train.run_dir = run_dir;
  o.gather.num_segments = config.learn().num_envs();
  o.gather.steps = config.learn().steps_per_rollout();
  o.gather.max_policy_lag = d.max_policy_lag();
  o.gather.wait_report_period = std::chrono::duration_cast<dds::Duration>(
      std::chrono::duration<double>(d.weights_wait_timeout_s()));
  o.train.checkpoint_every = d.checkpoint_every_iterations();
  o.train.keep_policy_every = d.keep_policy_every_iterations();
  o.train.max_iterations = d.max_iterations();
  o.train.max_env_steps = d.max_env_steps();
  o.train.max_wall_time_s = d.max_wall_time_s();
  o.actor_timeout_s = d.actor_timeout_s();
  if (config.has_sim() && d.stop_at_criterion().every_iterations() > 0) {
    o.train.criterion_every = d.stop_at_criterion().every_iterations();
    o.train.criterion =
        std::make_shared<CriterionCheck>(sim::MakeParams(config.sim()), d.stop_at_criterion());
  }
  return o;
}

StatusOr<RunDirLock> RunDirLock::Acquire(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "learner.lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Status::NotFound("{}: cannot open: {}", path, std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {0};
    const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
    ::close(fd);
    if (err == EWOULDBLOCK) {
      std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "unknown";
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      return Status::InvalidArgument(
          "{}: the run directory is in use by another learner (pid {}, lock {}); stop it first, or "
          "use another run dir",
          run_dir, pid, path);
    }
    // flock fails otherwise only on a file system without locks (ENOLCK): not reproduced in tests.
    return Status::Unavailable("{}: cannot lock: {}", path, std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  // Fails only on a full or failing file system after the open succeeded: not reproduced in tests.
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    const int err = errno;
    ::close(fd);
    return Status::Unavailable("{}: cannot record this process's pid: {}", path,
                               std::strerror(err));
  }
  return RunDirLock(fd);
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

Status RefuseOverDds(const config::LearnConfig& learn) {
  if (learn.scale_rewards()) {
    return Status::InvalidArgument(
        "learn.scale_rewards: not supported with actors over DDS: the reward scaler keeps a "
        "running return per batch row, and a batch of segments from actors is filled in arrival "
        "order, so a row does not continue the stream of the row before it; set it to false (an "
        "in-process run, whose row s is environment s, supports it)");
  }
  return Status::Ok();
}

StatusOr<learner::Learner> OpenLearner(const config::RunConfig& config, const std::string& run_dir,
                                       bool resume, const std::string& init_from) {
  RETURN_IF_ERROR(RefuseOverDds(config.learn()));
  if (config.learn().imitation_episodes() > 0) {
    if (!init_from.empty()) {
      return Status::InvalidArgument(
          "learn.imitation_episodes {}: the warm start by imitation starts a new run from the PID "
          "controller, --init-from from a trained learner: give one of them (set "
          "learn.imitation_episodes to 0 to start from --init-from)",
          config.learn().imitation_episodes());
    }
    if (!config.has_sim()) {
      return Status::InvalidArgument(
          "learn.imitation_episodes {} needs a sim section (the task the PID controller flies)",
          config.learn().imitation_episodes());
    }
  }
  const std::string path = CheckpointPath(run_dir);
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (resume && !init_from.empty()) {
    return Status::InvalidArgument(
        "--init-from starts a new run from a trained learner; a --resume continues the run's own "
        "checkpoint: give one of them");
  }
  if (resume) {
    if (!exists) return Status::NotFound("{}: --resume given but there is no checkpoint", path);
    StatusOr<learner::Learner> l = learner::LoadLearner(path, &config.learn());
    if (!l.ok()) return l.status().WithPrefix("cannot resume (checkpoint left untouched)");
    return l;
  }
  if (exists) {
    return Status::InvalidArgument(
        "{}: the run directory already has a checkpoint; pass --resume to continue it or use a new "
        "run directory",
        path);
  }
  if (!init_from.empty()) {
    StatusOr<learner::Learner> from = learner::LoadLearner(init_from, nullptr);
    if (!from.ok()) return from.status().WithPrefix("--init-from");
    StatusOr<learner::Learner> l = learner::Learner::WarmStart(config.learn(), from.value());
    if (!l.ok()) return l.status().WithPrefix(init_from);
    return l;
  }
  return learner::Learner(config.learn());
}

Status WarmStartNewRun(const config::RunConfig& config, bool resume, const std::string& init_from,
                       Learner* learner) {
  if (resume || !init_from.empty() || config.learn().imitation_episodes() <= 0) return Status::Ok();
  StatusOr<ImitationStats> s = WarmStartByImitation(config, learner);
  return s.ok() ? Status::Ok() : s.status();
}

Status RunLearner(learner::Learner& learner, const LearnerProcessOptions& options,
                  const LearnerIo& io, const std::atomic<bool>& stop) {
  RETURN_IF_ERROR(RefuseOverDds(learner.config()));
  ActorsSource source(io, options.gather, options.actor_timeout_s, learner.iteration(), stop);
  TrainOptions train = options.train;
  if (train.clock == nullptr) train.clock = io.clock;
  return Train(source, learner, train, stop);
}

}  // namespace truav::learner
