#include "learner/train.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "common/policy/policy_file.h"
#include "common/policy/rollout.h"
#include "learner/checkpoint.h"
#include "learner/run_recorder.h"

namespace truav::learner {
namespace {

namespace fs = std::filesystem;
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

// The stop rule that holds before iteration `it` + 1, or empty.
std::string StopRule(const TrainOptions& o, int64_t it, int64_t batch_steps, double elapsed_s) {
  if (o.max_iterations > 0 && it >= o.max_iterations)
    return fmt::format("reached {} iterations", it);
  if (o.max_env_steps > 0 && it * batch_steps >= o.max_env_steps) {
    return fmt::format("reached {} env steps", it * batch_steps);
  }
  if (o.max_wall_time_s > 0 && elapsed_s >= o.max_wall_time_s) {
    return fmt::format("reached the wall-time limit ({:.0f} s)", elapsed_s);
  }
  return "";
}

// The metrics of the iteration that updated `learner` with `batch` (times and the source's
// counters are the caller's).
dds::LearnerMetrics IterationMetrics(const Learner& learner, const SegmentBatch& batch,
                                     const UpdateStats& u, int64_t batch_steps) {
  dds::LearnerMetrics m;
  m.iteration = m.policy_version = static_cast<uint64_t>(learner.iteration());
  m.env_steps = static_cast<uint64_t>(learner.iteration() * batch_steps);
  const policy::EpisodeStatistics e =
      policy::SummarizeEpisodes(batch.episodes.begin(), batch.episodes.end());
  m.episodes = e.count;
  m.return_mean = e.return_mean;
  m.return_std = e.return_std;
  m.return_min = e.return_min;
  m.return_max = e.return_max;
  m.episode_length_mean = e.length_mean;
  m.survival_rate = e.survival_rate;
  m.policy_loss = Finite(u.loss.policy_loss);
  m.value_loss = Finite(u.loss.value_loss);
  m.entropy = Finite(u.loss.entropy);
  m.approx_kl = Finite(u.loss.approx_kl);
  m.clip_fraction = Finite(u.loss.clip_fraction);
  m.explained_variance = Finite(u.explained_variance);
  m.learning_rate = Finite(u.learning_rate);
  return m;
}

// The progress line, with the time left by the nearest stop rule (from this process's mean
// iteration time).
void LogProgress(const TrainOptions& o, const dds::LearnerMetrics& m, int64_t first_iteration,
                 int64_t batch_steps, double iteration_s, uint64_t dropped) {
  const double per_it = m.wall_time_s / static_cast<double>(m.iteration - first_iteration);
  double remaining = -1;
  auto nearer = [&](double r) { remaining = remaining < 0 ? r : std::min(remaining, r); };
  if (o.max_iterations > 0) nearer((o.max_iterations - static_cast<int64_t>(m.iteration)) * per_it);
  if (o.max_env_steps > 0) {
    nearer((static_cast<double>(o.max_env_steps) - m.env_steps) / batch_steps * per_it);
  }
  if (o.max_wall_time_s > 0) nearer(o.max_wall_time_s - m.wall_time_s);
  const double wall = iteration_s > 0 ? iteration_s : 1;
  spdlog::info(
      "iter {}{} | steps {} | return {:.3f} | length {:.1f} | survived {:.0f}% crashed "
      "{:.0f}% ({} episodes) | {:.0f} steps/s | elapsed {} | remaining {} | wait "
      "{:.0f}% update {:.0f}% dds {:.2f}% | actors {} | dropped {}",
      m.iteration, o.max_iterations > 0 ? fmt::format("/{}", o.max_iterations) : std::string(),
      m.env_steps, m.return_mean, m.episode_length_mean, 100 * m.survival_rate,
      m.episodes ? 100 * (1 - m.survival_rate) : 0.0, m.episodes, m.env_steps_per_s,
      Hms(m.wall_time_s), Hms(remaining), 100 * m.time_wait_s / wall, 100 * m.time_update_s / wall,
      100 * m.time_dds_s / wall, m.actors_alive, dropped);
}

// A policy snapshot and the periodic checkpoint, when the iteration is due for them. After the
// iteration's metrics.csv row: a learner killed in between leaves a row past its checkpoint,
// which the resume drops, never a checkpoint without its row.
Status SaveDue(const TrainOptions& o, const Learner& learner) {
  const int64_t it = learner.iteration();
  if (o.checkpoint_every > 0 && it % o.checkpoint_every == 0) {
    RETURN_IF_ERROR(SaveLearner(learner, CheckpointPath(o.run_dir)));
  }
  if (o.keep_policy_every > 0 && it % o.keep_policy_every == 0) {
    RETURN_IF_ERROR(policy::SavePolicy(learner.policy(), PolicySnapshotPath(o.run_dir, it)));
  }
  return Status::Ok();
}

// The run's criterion checks: every criterion_every iterations a check, its validation.csv row
// and, for a check that meets the criterion or beats the best completed one, policy.bin; then
// criterion.json when the criterion is met, or at the end with the last check.
class Validation {
 public:
  Validation(const TrainOptions& o, const RunRecorder& rec, bool resumed)
      : o_(o), policy_path_((fs::path(o.run_dir) / "policy.bin").string()), resumed_(resumed) {
    // A resumed run keeps its policy.bin unless it does better.
    std::error_code ec;
    if (o_.criterion != nullptr && fs::exists(policy_path_, ec)) best_ = rec.BestCompletedCheck();
  }
  bool met() const { return last_.has_value() && last_->r.met; }

  Status AfterIteration(const Learner& learner, uint64_t env_steps, const Clock::time_point& start,
                        const dds::Clock& clock, double earlier_training_s, RunRecorder& rec) {
    if (o_.criterion == nullptr || o_.criterion_every <= 0 ||
        learner.iteration() % o_.criterion_every != 0) {
      return Status::Ok();
    }
    // The actors already run the new weights, so the check overlaps their next rollout.
    const int to_beat = best_.has_value() ? best_->r.failures : std::numeric_limits<int>::max();
    last_ = CheckRecord{o_.criterion->Check(learner.policy(), to_beat), learner.iteration(),
                        static_cast<int64_t>(env_steps), 0, 0};
    const CriterionResult& r = last_->r;
    check_s_ += r.seconds;
    const double wall_s = last_->wall_s = Seconds(clock.Now() - start);
    last_->training_s = earlier_training_s + wall_s;
    RETURN_IF_ERROR(rec.Check(*last_));
    const bool better = !r.gave_up_early && (!best_.has_value() || r.failures < best_->r.failures);
    const auto& a = r.mean_abs_final_angle_deg;
    spdlog::info(
        "validation at iteration {}: success {:.1f}% of {} episodes{} | mean |final "
        "angle| {:.2f} / {:.2f} / {:.2f} deg | speed {:.2f} m/s | criterion {}{} | check "
        "{:.2f} s ({:.1f}% of the time so far)",
        learner.iteration(), 100 * r.success_rate, r.episodes,
        r.gave_up_early ? " (gave up: cannot meet the criterion or beat the best)" : "", a[0], a[1],
        a[2], r.mean_final_speed_m_s, r.met ? "MET" : "not met", better ? " | best so far" : "",
        r.seconds, wall_s > 0 ? 100 * check_s_ / wall_s : 0.0);
    if (better) best_ = last_;
    if (better || r.met) RETURN_IF_ERROR(policy::SavePolicy(learner.policy(), policy_path_));
    if (!r.met) return Status::Ok();
    RETURN_IF_ERROR(rec.Criterion(o_.criterion->criterion(), *last_, best_, check_s_, resumed_));
    spdlog::info(
        "stop: the success criterion is met at iteration {} ({} env steps, {:.1f} s of "
        "training); its policy is {}",
        learner.iteration(), env_steps, wall_s, policy_path_);
    return Status::Ok();
  }

  // criterion.json with the last check when none met the criterion, and the cost of the checks.
  void Finish(const RunRecorder& rec, double total_s) const {
    if (o_.criterion == nullptr) return;
    if (last_.has_value() && !last_->r.met) {
      Status w = rec.Criterion(o_.criterion->criterion(), *last_, best_, check_s_, resumed_);
      if (!w.ok()) spdlog::warn("{}", w.message());
      if (best_.has_value()) {
        spdlog::info(
            "the success criterion was not met (last check at iteration {}); {} is the best "
            "validated policy: iteration {}, success {:.1f}% of {} validation episodes",
            last_->iteration, policy_path_, best_->iteration, 100 * best_->r.success_rate,
            best_->r.episodes);
      } else {
        spdlog::info("the success criterion was not met (last check at iteration {})",
                     last_->iteration);
      }
    }
    spdlog::info("criterion checks took {:.1f} s of {:.1f} s ({:.1f}%)", check_s_, total_s,
                 total_s > 0 ? 100 * check_s_ / total_s : 0.0);
  }

 private:
  const TrainOptions& o_;
  std::string policy_path_;
  bool resumed_;
  double check_s_ = 0;
  std::optional<CheckRecord> last_;
  std::optional<CheckRecord> best_;  // the best completed check; policy.bin until one meets it
};

}  // namespace

std::string CheckpointPath(const std::string& run_dir) {
  return (fs::path(run_dir) / "checkpoint.bin").string();
}

std::string PolicySnapshotPath(const std::string& run_dir, int64_t iteration) {
  char name[32];
  std::snprintf(name, sizeof(name), "policy-%07lld.bin", static_cast<long long>(iteration));
  return (fs::path(run_dir) / "policies" / name).string();
}

Status Train(ExperienceSource& source, Learner& learner, const TrainOptions& o,
             const std::atomic<bool>& stop,
             const std::function<void(const dds::LearnerMetrics&)>& on_iteration) {
  const dds::Clock& clock = o.clock ? *o.clock : dds::SystemClock::Instance();
  ASSIGN_OR_RETURN(RunRecorder rec, RunRecorder::Open({o.run_dir, learner.iteration(),
                                                       o.criterion != nullptr, o.record_segments}));
  if (o.keep_policy_every > 0) {
    std::error_code ec;
    fs::create_directories(fs::path(o.run_dir) / "policies", ec);
    if (ec) return Status::Unavailable("{}/policies: cannot create: {}", o.run_dir, ec.message());
  }
  const int64_t batch_steps =
      int64_t{learner.config().num_envs()} * learner.config().steps_per_rollout();
  const auto start = clock.Now();
  const int64_t first_iteration = learner.iteration();
  // The training time of the earlier processes of this run, from the checkpoint (0 for a new
  // learner): this process's time is added to it in metrics.csv and in every checkpoint.
  const double earlier_training_s = learner.training_time_s();
  Validation validation(o, rec, first_iteration > 0);
  spdlog::info("learner at iteration {} ({} env steps); batch {} segments x {} steps",
               first_iteration, first_iteration * batch_steps, learner.config().num_envs(),
               learner.config().steps_per_rollout());

  Status result = source.Publish(learner.policy());
  SegmentBatch batch;
  uint64_t dropped_before = 0;
  while (result.ok() && !validation.met() && !stop.load()) {
    const std::string rule =
        StopRule(o, learner.iteration(), batch_steps, Seconds(clock.Now() - start));
    if (!rule.empty()) {
      spdlog::info("stop: {}", rule);
      break;
    }
    const auto t0 = clock.Now();
    const int64_t busy0 = source.TransportBusyNs();
    result = source.Collect(learner.policy(), &batch);
    if (source.stopped()) result = Status::Ok();
    if (!result.ok() || source.stopped()) break;
    const auto t1 = clock.Now();
    StatusOr<UpdateStats> u = learner.Update(batch);
    if (!u.ok()) {
      result = u.status().WithPrefix("update");
      break;
    }
    const auto t2 = clock.Now();
    if (!(result = source.Publish(learner.policy())).ok()) break;

    dds::LearnerMetrics m = IterationMetrics(learner, batch, u.value(), batch_steps);
    source.AddCounters(&m);
    m.time_wait_s = Seconds(t1 - t0);
    m.time_update_s = Seconds(t2 - t1);
    const auto t3 = clock.Now();
    // The transport time of the metrics sample itself is counted in the next iteration.
    m.time_dds_s = static_cast<double>(source.TransportBusyNs() - busy0) * 1e-9;
    m.wall_time_s = Seconds(t3 - start);
    const double iteration_s = Seconds(t3 - t0);
    m.env_steps_per_s = iteration_s > 0 ? static_cast<double>(batch_steps) / iteration_s : 0;
    source.Report(m);
    learner.set_training_time_s(earlier_training_s + m.wall_time_s);
    if (!(result = rec.Iteration(m, learner.training_time_s(), source.LastBatchKeys())).ok()) break;
    if (!(result = SaveDue(o, learner)).ok()) break;
    LogProgress(o, m, first_iteration, batch_steps, iteration_s,
                m.segments_dropped - dropped_before);
    dropped_before = m.segments_dropped;
    if (on_iteration) on_iteration(m);
    result = validation.AfterIteration(learner, m.env_steps, start, clock, earlier_training_s, rec);
  }
  validation.Finish(rec, Seconds(clock.Now() - start));
  if (source.stopped() || stop.load()) spdlog::info("stop requested");
  source.LogSummary();
  learner.set_training_time_s(earlier_training_s + Seconds(clock.Now() - start));
  Status saved = SaveLearner(learner, CheckpointPath(o.run_dir));
  if (saved.ok()) {
    spdlog::info("checkpoint at iteration {}: {}", learner.iteration(), CheckpointPath(o.run_dir));
  }
  return result.ok() ? saved : result;
}

}  // namespace truav::learner
