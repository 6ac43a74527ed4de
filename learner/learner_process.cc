#include "learner/learner_process.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>

#include "common/atomic_file.h"
#include "common/policy/policy_file.h"
#include "common/sim/params.h"
#include "learner/checkpoint.h"
#include "learner/metrics_csv.h"

namespace truav::learner {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
double Finite(double x) { return std::isfinite(x) ? x : 0.0; }

std::string Hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// Return and length statistics of the episodes that ended in the batch.
void EpisodeStats(const learner::SegmentBatch& b, dds::LearnerMetrics* m) {
  m->episodes = b.episodes.size();
  if (b.episodes.empty()) return;
  double sum = 0, sq = 0, len = 0, survived = 0;
  m->return_min = b.episodes[0].total_reward;
  m->return_max = b.episodes[0].total_reward;
  for (const learner::EpisodeSummary& e : b.episodes) {
    sum += e.total_reward;
    sq += e.total_reward * e.total_reward;
    len += e.length;
    survived += e.terminated ? 0 : 1;
    m->return_min = std::min(m->return_min, e.total_reward);
    m->return_max = std::max(m->return_max, e.total_reward);
  }
  const double n = static_cast<double>(b.episodes.size());
  m->return_mean = sum / n;
  m->return_std = std::sqrt(std::max(0.0, sq / n - m->return_mean * m->return_mean));
  m->episode_length_mean = len / n;
  m->survival_rate = survived / n;
}

// The cumulative counters of the learner's metrics, as of now.
void FillCounters(const GatherCounters& gc, const LearnerIo& io, dds::LearnerMetrics* m) {
  m->segments_used = gc.used;
  m->segments_invalid = io.segments_invalid ? io.segments_invalid() : 0;
  m->status_invalid = io.status_invalid ? io.status_invalid() : 0;
  m->segments_stale = gc.stale;
  m->segments_ahead = gc.ahead;
  m->segments_duplicate = gc.duplicate;
  m->segments_seq_jump = gc.seq_jump;
  m->segments_wrong_shape = gc.wrong_shape;
  m->segments_logprob_mismatch = gc.logprob_mismatch;
  m->segments_dropped = gc.dropped() + m->segments_invalid;
}

uint64_t NewSession() {
  uint64_t session = 0;
  while (session == 0) session = (uint64_t{std::random_device{}()} << 32) | std::random_device{}();
  return session;
}

// Which actors are alive: heard from (status or segment) within the timeout.
class ActorRoster {
 public:
  explicit ActorRoster(double timeout_s)
      : timeout_(
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s))) {
  }
  void Heard(uint32_t actor, Clock::time_point t) {
    auto& last = last_[actor];
    last = std::max(last, t);
  }
  uint32_t Alive(Clock::time_point now) const {
    uint32_t n = 0;
    for (const auto& [id, t] : last_) n += (now - t) <= timeout_ ? 1 : 0;
    return n;
  }

 private:
  Clock::duration timeout_;
  std::map<uint32_t, Clock::time_point> last_;
};

// One criterion check and when it ran.
struct CheckRecord {
  CriterionResult r;
  int64_t iteration = 0, env_steps = 0;
  double wall_s = 0;      // this process's time at the check
  double training_s = 0;  // the run's training time at the check, over every process
};

// <run-dir>/criterion.json: whether the criterion was met, when, and with what (the check that
// met it, or the last check when none did), and the best completed check, whose policy is
// policy.bin when none met it.
Status WriteCriterionJson(const std::filesystem::path& dir, const config::StopAtCriterion& c,
                          const CheckRecord& check, const std::optional<CheckRecord>& best,
                          double check_s, bool resumed) {
  auto validation = [&c](const CriterionResult& r) {
    const auto& a = r.mean_abs_final_angle_deg;
    return fmt::format(
        "{{\"seed\": {}, \"episodes\": {}, \"success_rate\": {:.6f}, \"failures\": {}, "
        "\"mean_abs_final_roll_deg\": {:.4f}, \"mean_abs_final_pitch_deg\": {:.4f}, "
        "\"mean_abs_final_yaw_deg\": {:.4f}, \"mean_final_speed_m_s\": {:.4f}}}",
        c.seed(), r.episodes, r.success_rate, r.failures, a[0], a[1], a[2], r.mean_final_speed_m_s);
  };
  const std::string best_json =
      best.has_value() ? fmt::format("{{\"iteration\": {}, \"env_steps\": {}, \"validation\": {}}}",
                                     best->iteration, best->env_steps, validation(best->r))
                       : std::string("null");
  const std::string json = fmt::format(
      "{{\n  \"met\": {},\n  \"iteration\": {},\n  \"env_steps\": {},\n"
      "  \"wall_time_s\": {:.3f},\n  \"training_time_s\": {:.3f},\n  \"resumed\": {},\n"
      "  \"check_time_s\": {:.3f},\n"
      "  \"validation\": {},\n"
      "  \"best\": {},\n"
      "  \"criterion\": {{\"min_success_rate\": {}, \"max_mean_abs_angle_deg\": {}, "
      "\"min_mean_speed_m_s\": {}, \"max_mean_speed_m_s\": {}}}\n}}\n",
      check.r.met, check.iteration, check.env_steps, check.wall_s, check.training_s, resumed,
      check_s, validation(check.r), best_json, c.min_success_rate(), c.max_mean_abs_angle_deg(),
      c.min_mean_speed_m_s(), c.max_mean_speed_m_s());
  return WriteFileAtomically((dir / "criterion.json").string(), json);
}

// The completed check (not given up early) with the fewest failures in validation.csv (the
// earliest of equals), or none: a resumed learner keeps policy.bin unless it does better.
std::optional<CheckRecord> BestCompletedCheck(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.string().c_str(), "r");
  if (f == nullptr) return std::nullopt;
  std::optional<CheckRecord> best;
  char line[512];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    long long it = 0, steps = 0;
    int episodes = 0, gave_up = 0, met = 0;
    double wall = 0, success = 0, roll = 0, pitch = 0, yaw = 0, speed = 0, secs = 0;
    if (std::sscanf(line, "%lld,%lld,%lf,%d,%d,%lf,%lf,%lf,%lf,%lf,%d,%lf", &it, &steps, &wall,
                    &episodes, &gave_up, &success, &roll, &pitch, &yaw, &speed, &met,
                    &secs) != 12 ||
        gave_up != 0 || episodes <= 0) {
      continue;  // the header, or a check that gave up
    }
    CheckRecord c;
    c.r.met = met != 0;
    c.r.episodes = episodes;
    c.r.success_rate = success;
    c.r.failures = static_cast<int>(std::lround((1.0 - success) * episodes));
    c.r.mean_abs_final_angle_deg = {roll, pitch, yaw};
    c.r.mean_final_speed_m_s = speed;
    c.iteration = it;
    c.env_steps = steps;
    c.wall_s = wall;
    if (!best.has_value() || c.r.failures < best->r.failures) best = c;
  }
  std::fclose(f);
  return best;
}

}  // namespace

LearnerProcessOptions OptionsFromConfig(const config::RunConfig& config,
                                        const std::string& run_dir) {
  const config::DistConfig& d = config.dist();
  LearnerProcessOptions o;
  o.run_dir = run_dir;
  o.gather.num_segments = config.learn().num_envs();
  o.gather.steps = config.learn().steps_per_rollout();
  o.gather.max_policy_lag = d.max_policy_lag();
  o.gather.wait_report_period = std::chrono::duration_cast<dds::Duration>(
      std::chrono::duration<double>(d.weights_wait_timeout_s()));
  o.checkpoint_every = d.checkpoint_every_iterations();
  o.keep_policy_every = d.keep_policy_every_iterations();
  o.max_iterations = d.max_iterations();
  o.max_env_steps = d.max_env_steps();
  o.max_wall_time_s = d.max_wall_time_s();
  o.actor_timeout_s = d.actor_timeout_s();
  if (config.has_sim() && d.stop_at_criterion().every_iterations() > 0) {
    o.criterion_every = d.stop_at_criterion().every_iterations();
    o.criterion =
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

std::string CheckpointPath(const std::string& run_dir) {
  return (std::filesystem::path(run_dir) / "checkpoint.bin").string();
}

std::string PolicySnapshotPath(const std::string& run_dir, int64_t iteration) {
  char name[32];
  std::snprintf(name, sizeof(name), "policy-%07lld.bin", static_cast<long long>(iteration));
  return (std::filesystem::path(run_dir) / "policies" / name).string();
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

Status RunLearner(learner::Learner& learner, const LearnerProcessOptions& options,
                  const LearnerIo& io, const std::atomic<bool>& stop) {
  RETURN_IF_ERROR(RefuseOverDds(learner.config()));
  const dds::Clock& clock = io.clock ? *io.clock : dds::SystemClock::Instance();
  const std::filesystem::path dir(options.run_dir);
  // A resumed learner redoes the iterations after its checkpoint: their old rows go.
  ASSIGN_OR_RETURN(MetricsCsv csv,
                   MetricsCsv::Open((dir / "metrics.csv").string(), learner.iteration()));
  if (options.keep_policy_every > 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir / "policies", ec);
    if (ec)
      return Status::Unavailable("{}: cannot create: {}", (dir / "policies").string(),
                                 ec.message());
  }
  FILE* audit = nullptr;
  if (options.record_segments) {
    audit = std::fopen((dir / "segments.csv").string().c_str(), "a");
    if (audit == nullptr)
      return Status::Unavailable("{}: cannot open", (dir / "segments.csv").string());
  }
  const int64_t batch_steps =
      static_cast<int64_t>(options.gather.num_segments) * options.gather.steps;
  auto busy = [&] { return io.transport_busy_ns ? io.transport_busy_ns() : int64_t{0}; };

  // Weights of the current policy; version = iteration, which starts again from the checkpoint
  // after a --resume: a session of its own tells actors that this is a new learner. A new
  // session also makes actors that follow weights this learner does not have (a forged or
  // replayed sample) adopt the current policy again (announce_again below).
  uint64_t session = NewSession();
  auto publish_weights = [&]() -> Status {
    dds::PolicyWeights w;
    w.learner_session = session;
    w.version = static_cast<uint64_t>(learner.iteration());
    w.iteration = w.version;
    w.policy = policy::EncodePolicy(learner.policy());
    Status s = io.weights->Publish(w);
    if (!s.ok()) return s.WithPrefix("publishing weights");
    return Status::Ok();
  };

  ActorRoster roster(options.actor_timeout_s);
  std::vector<dds::ActorStatus> statuses;
  auto drain_status = [&] {
    if (io.status == nullptr) return;
    statuses.clear();
    if (io.status->Take(&statuses, 1024, dds::Duration::zero()).ok()) {
      for (const dds::ActorStatus& s : statuses) roster.Heard(s.actor_id, clock.Now());
    }
  };

  // While a batch waits, the latest iteration's metrics go out again every few seconds with the
  // counters current and the reason (a heartbeat), and the reason is logged as a warning once per
  // stall (again only when its cause changes).
  dds::LearnerMetrics latest;
  latest.iteration = latest.policy_version = static_cast<uint64_t>(learner.iteration());
  latest.env_steps = static_cast<uint64_t>(learner.iteration() * batch_steps);
  std::string stall_warned;                     // the cause of this stall already warned about
  const DdsExperienceSource* gather = nullptr;  // source, once made
  std::function<void(bool)> announce_again;
  DdsExperienceSource source(io.segments, options.gather, &clock, &stop, [&](const WaitReport& r) {
    drain_status();
    const std::string reason =
        fmt::format("waiting for segments of policy version {}: {}", learner.iteration(), r.reason);
    dds::LearnerMetrics beat = latest;
    FillCounters(gather->counters(), io, &beat);
    beat.actors_alive = roster.Alive(clock.Now());
    beat.wait_reason = reason;
    beat.wait_s = r.waited_s;
    beat.timestamp_ns = 0;
    Status ms = io.metrics->Publish(beat);
    if (!ms.ok()) spdlog::warn("publishing metrics: {}", ms.message());
    if (!r.report) return;
    if (r.cause != stall_warned) {
      spdlog::warn("{} (after {:.1f} s; actors alive {})", reason, r.waited_s, beat.actors_alive);
      stall_warned = r.cause;
    } else {
      spdlog::info("{} (after {:.1f} s; actors alive {})", reason, r.waited_s, beat.actors_alive);
    }
    announce_again(true);
    if (r.nothing_arrived) {
      // Nothing is flowing (segments lost, actors restarted): tell them again what to run.
      Status s = publish_weights();
      if (!s.ok()) spdlog::warn("{}", s.message());
    }
  });
  gather = &source;
  // Actors whose segments have gone unused for their policy for a report period follow weights
  // this learner does not have: the current weights again under a new session, which every actor
  // adopts (docs/wire.md); now, or with the next weights (publish_now false).
  announce_again = [&](bool publish_now) {
    const auto off = source.OffPolicyActors(options.gather.wait_report_period);
    if (off.empty()) return;
    std::string who;
    for (const auto& [id, what] : off) who += (who.empty() ? "" : ", ") + what;
    session = NewSession();
    spdlog::warn("{}: announcing the weights again under a new learner session", who);
    source.ForgetOffPolicy();
    if (!publish_now) return;
    Status s = publish_weights();
    if (!s.ok()) spdlog::warn("{}", s.message());
  };

  const auto start = clock.Now();
  const int64_t first_iteration = learner.iteration();
  // The training time of the earlier processes of this run, from the checkpoint (0 for a new
  // learner): this process's time is added to it in metrics.csv and in every checkpoint.
  const double earlier_training_s = learner.training_time_s();
  auto training_time = [&] { return earlier_training_s + Seconds(clock.Now() - start); };
  Status result = publish_weights();
  spdlog::info(
      "learner at iteration {} ({} env steps); batch {} segments x {} steps, max policy "
      "lag {}",
      learner.iteration(), learner.iteration() * batch_steps, options.gather.num_segments,
      options.gather.steps, options.gather.max_policy_lag);
  learner::SegmentBatch batch;
  uint64_t dropped_before = 0;
  FILE* validation = nullptr;
  if (options.criterion != nullptr) {
    const std::filesystem::path vpath = dir / "validation.csv";
    RETURN_IF_ERROR(TruncateCsvAfterIteration(vpath.string(), learner.iteration()));
    const bool fresh = !std::filesystem::exists(vpath);
    validation = std::fopen(vpath.string().c_str(), "a");
    if (validation == nullptr) return Status::Unavailable("{}: cannot open", vpath.string());
    if (fresh) {
      std::fprintf(validation,
                   "iteration,env_steps,wall_time_s,episodes,gave_up_early,success_rate,"
                   "mean_abs_final_roll_deg,mean_abs_final_pitch_deg,"
                   "mean_abs_final_yaw_deg,mean_final_speed_m_s,met,check_s\n");
    }
  }
  double check_seconds = 0;
  std::optional<CheckRecord> last_check;
  // The best completed check so far; its policy is policy.bin until one meets the criterion.
  std::optional<CheckRecord> best;
  if (options.criterion != nullptr && std::filesystem::exists(dir / "policy.bin")) {
    best = BestCompletedCheck(dir / "validation.csv");
  }
  while (result.ok() && !(last_check.has_value() && last_check->r.met)) {
    const int64_t it = learner.iteration();
    const double elapsed = Seconds(clock.Now() - start);
    if (options.max_iterations > 0 && it >= options.max_iterations) {
      spdlog::info("stop: reached {} iterations", it);
      break;
    }
    if (options.max_env_steps > 0 && it * batch_steps >= options.max_env_steps) {
      spdlog::info("stop: reached {} env steps", it * batch_steps);
      break;
    }
    if (options.max_wall_time_s > 0 && elapsed >= options.max_wall_time_s) {
      spdlog::info("stop: reached the wall-time limit ({:.0f} s)", elapsed);
      break;
    }

    const auto t0 = clock.Now();
    const int64_t busy0 = busy();
    Status s = source.Collect(learner.policy(), &batch);
    if (source.stopped()) break;
    if (!s.ok()) {
      result = s;
      break;
    }
    stall_warned.clear();
    announce_again(false);  // an actor may be off the policy while others fill the batches
    const auto t1 = clock.Now();
    StatusOr<learner::UpdateStats> u = learner.Update(batch);
    if (!u.ok()) {
      result = u.status().WithPrefix("update");
      break;
    }
    const auto t2 = clock.Now();
    result = publish_weights();
    if (!result.ok()) break;
    for (const auto& [id, t] : source.last_heard()) roster.Heard(id, t);
    drain_status();

    dds::LearnerMetrics m;
    m.iteration = static_cast<uint64_t>(learner.iteration());
    m.env_steps = static_cast<uint64_t>(learner.iteration() * batch_steps);
    m.policy_version = static_cast<uint64_t>(learner.iteration());
    EpisodeStats(batch, &m);
    const learner::UpdateStats& st = u.value();
    m.policy_loss = Finite(st.loss.policy_loss);
    m.value_loss = Finite(st.loss.value_loss);
    m.entropy = Finite(st.loss.entropy);
    m.approx_kl = Finite(st.loss.approx_kl);
    m.clip_fraction = Finite(st.loss.clip_fraction);
    m.explained_variance = Finite(st.explained_variance);
    m.learning_rate = Finite(st.learning_rate);
    m.actors_alive = roster.Alive(clock.Now());
    FillCounters(source.counters(), io, &m);
    m.time_wait_s = Seconds(t1 - t0);
    m.time_update_s = Seconds(t2 - t1);
    if (audit != nullptr) {
      for (const SegmentKey& k : source.last_batch()) {
        std::fprintf(audit, "%lld,%u,%u,%llu,%llu,%llu\n", static_cast<long long>(m.iteration),
                     k.actor_id, k.env_instance, static_cast<unsigned long long>(k.seq),
                     static_cast<unsigned long long>(k.policy_version),
                     static_cast<unsigned long long>(k.incarnation));
      }
      std::fflush(audit);
    }
    const auto t3 = clock.Now();
    const double wall = Seconds(t3 - t0);
    // DDS time of the metrics sample itself is counted in the next iteration.
    m.time_dds_s = static_cast<double>(busy() - busy0) * 1e-9;
    m.wall_time_s = Seconds(t3 - start);
    m.env_steps_per_s = wall > 0 ? static_cast<double>(batch_steps) / wall : 0;
    Status ms = io.metrics->Publish(m);
    if (!ms.ok()) spdlog::warn("publishing metrics: {}", ms.message());
    latest = m;
    learner.set_training_time_s(earlier_training_s + m.wall_time_s);
    result = csv.Append(m, learner.training_time_s());
    if (!result.ok()) break;
    // The row goes to metrics.csv before the checkpoint: a learner killed in between leaves a
    // row past its checkpoint, which the resume truncates, never a checkpoint without its row.
    // The checkpoint's own time is counted in the next iteration's wall time.
    if (options.checkpoint_every > 0 && learner.iteration() % options.checkpoint_every == 0) {
      result = learner::SaveLearner(learner, CheckpointPath(options.run_dir));
      if (!result.ok()) break;
    }
    if (options.keep_policy_every > 0 && learner.iteration() % options.keep_policy_every == 0) {
      result = policy::SavePolicy(learner.policy(),
                                  PolicySnapshotPath(options.run_dir, learner.iteration()));
      if (!result.ok()) break;
    }

    // Progress: remaining time from the mean iteration time of this process.
    const double per_it =
        m.wall_time_s / static_cast<double>(learner.iteration() - first_iteration);
    double remaining = -1;
    if (options.max_iterations > 0)
      remaining = (options.max_iterations - learner.iteration()) * per_it;
    if (options.max_env_steps > 0) {
      const double r =
          (static_cast<double>(options.max_env_steps) - m.env_steps) / batch_steps * per_it;
      remaining = remaining < 0 ? r : std::min(remaining, r);
    }
    if (options.max_wall_time_s > 0) {
      const double r = options.max_wall_time_s - m.wall_time_s;
      remaining = remaining < 0 ? r : std::min(remaining, r);
    }
    const std::string of =
        options.max_iterations > 0 ? fmt::format("/{}", options.max_iterations) : std::string();
    spdlog::info(
        "iter {}{} | steps {} | return {:.3f} | length {:.1f} | survived {:.0f}% crashed "
        "{:.0f}% ({} episodes) | {:.0f} steps/s | elapsed {} | remaining {} | wait "
        "{:.0f}% update {:.0f}% dds {:.2f}% | actors {} | dropped {}",
        m.iteration, of, m.env_steps, m.return_mean, m.episode_length_mean, 100 * m.survival_rate,
        m.episodes ? 100 * (1 - m.survival_rate) : 0.0, m.episodes, m.env_steps_per_s,
        Hms(m.wall_time_s), Hms(remaining), 100 * m.time_wait_s / wall,
        100 * m.time_update_s / wall, 100 * m.time_dds_s / wall, m.actors_alive,
        m.segments_dropped - dropped_before);
    dropped_before = m.segments_dropped;

    if (options.criterion != nullptr && options.criterion_every > 0 &&
        learner.iteration() % options.criterion_every == 0) {
      // The actors already run the new weights, so the check overlaps their next rollout.
      last_check =
          CheckRecord{options.criterion->Check(
                          learner.policy(),
                          best.has_value() ? best->r.failures : std::numeric_limits<int>::max()),
                      learner.iteration(), static_cast<int64_t>(m.env_steps), 0, 0};
      const CriterionResult& r = last_check->r;
      check_seconds += r.seconds;
      const double wall_s = last_check->wall_s = Seconds(clock.Now() - start);
      last_check->training_s = earlier_training_s + wall_s;
      const auto& a = r.mean_abs_final_angle_deg;
      std::fprintf(validation, "%lld,%lld,%.3f,%d,%d,%.6f,%.4f,%.4f,%.4f,%.4f,%d,%.4f\n",
                   static_cast<long long>(learner.iteration()), static_cast<long long>(m.env_steps),
                   wall_s, r.episodes, r.gave_up_early ? 1 : 0, r.success_rate, a[0], a[1], a[2],
                   r.mean_final_speed_m_s, r.met ? 1 : 0, r.seconds);
      std::fflush(validation);
      const bool better = !r.gave_up_early && (!best.has_value() || r.failures < best->r.failures);
      spdlog::info(
          "validation at iteration {}: success {:.1f}% of {} episodes{} | mean |final "
          "angle| {:.2f} / {:.2f} / {:.2f} deg | speed {:.2f} m/s | criterion {}{} | check "
          "{:.2f} s ({:.1f}% of the time so far)",
          learner.iteration(), 100 * r.success_rate, r.episodes,
          r.gave_up_early ? " (gave up: cannot meet the criterion or beat the best)" : "", a[0],
          a[1], a[2], r.mean_final_speed_m_s, r.met ? "MET" : "not met",
          better ? " | best so far" : "", r.seconds,
          wall_s > 0 ? 100 * check_seconds / wall_s : 0.0);
      if (better || r.met) {
        if (better) best = last_check;
        result = policy::SavePolicy(learner.policy(), (dir / "policy.bin").string());
        if (!result.ok()) break;
      }
      if (r.met) {
        result = WriteCriterionJson(dir, options.criterion->criterion(), *last_check, best,
                                    check_seconds, first_iteration > 0);
        if (!result.ok()) break;
        spdlog::info(
            "stop: the success criterion is met at iteration {} ({} env steps, {:.1f} s "
            "of training); its policy is {}",
            learner.iteration(), m.env_steps, wall_s, (dir / "policy.bin").string());
      }
    }
  }
  if (validation != nullptr) {
    std::fclose(validation);
    const double total = Seconds(clock.Now() - start);
    if (last_check.has_value() && !last_check->r.met) {
      Status w = WriteCriterionJson(dir, options.criterion->criterion(), *last_check, best,
                                    check_seconds, first_iteration > 0);
      if (!w.ok()) spdlog::warn("{}", w.message());
      if (best.has_value()) {
        spdlog::info(
            "the success criterion was not met (last check at iteration {}); {} is the best "
            "validated policy: iteration {}, success {:.1f}% of {} validation episodes",
            last_check->iteration, (dir / "policy.bin").string(), best->iteration,
            100 * best->r.success_rate, best->r.episodes);
      } else {
        spdlog::info("the success criterion was not met (last check at iteration {})",
                     last_check->iteration);
      }
    }
    spdlog::info("criterion checks took {:.1f} s of {:.1f} s ({:.1f}%)", check_seconds, total,
                 total > 0 ? 100 * check_seconds / total : 0.0);
  }
  if (audit != nullptr) std::fclose(audit);
  if (source.stopped()) spdlog::info("stop requested");
  const GatherCounters& c = source.counters();
  spdlog::info(
      "segments: {} received, {} used; dropped {} invalid, {} stale, {} ahead, {} "
      "duplicate, {} seq jumps, {} wrong length, {} log-prob mismatches",
      c.received, c.used, io.segments_invalid ? io.segments_invalid() : 0, c.stale, c.ahead,
      c.duplicate, c.seq_jump, c.wrong_shape, c.logprob_mismatch);
  learner.set_training_time_s(training_time());
  Status saved = learner::SaveLearner(learner, CheckpointPath(options.run_dir));
  if (saved.ok()) {
    spdlog::info("checkpoint at iteration {}: {}", learner.iteration(),
                 CheckpointPath(options.run_dir));
  }
  if (!result.ok()) return result;
  return saved;
}

}  // namespace truav::learner
