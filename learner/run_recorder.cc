#include "learner/run_recorder.h"

#include <cmath>
#include <filesystem>

#include "common/atomic_file.h"

namespace truav::learner {
namespace {

namespace fs = std::filesystem;

constexpr char kValidationHeader[] =
    "iteration,env_steps,wall_time_s,episodes,gave_up_early,success_rate,"
    "mean_abs_final_roll_deg,mean_abs_final_pitch_deg,mean_abs_final_yaw_deg,"
    "mean_final_speed_m_s,met,check_s";

// A JSON number with `digits` decimals, or null when x is not finite (JSON has no NaN).
std::string Json(double x, int digits) {
  return std::isfinite(x) ? fmt::format("{:.{}f}", x, digits) : std::string("null");
}

std::string ValidationJson(const config::StopAtCriterion& c, const CriterionResult& r) {
  const auto& a = r.mean_abs_final_angle_deg;
  return fmt::format(
      "{{\"seed\": {}, \"episodes\": {}, \"success_rate\": {}, \"failures\": {}, "
      "\"mean_abs_final_roll_deg\": {}, \"mean_abs_final_pitch_deg\": {}, "
      "\"mean_abs_final_yaw_deg\": {}, \"mean_final_speed_m_s\": {}}}",
      c.seed(), r.episodes, Json(r.success_rate, 6), r.failures, Json(a[0], 4), Json(a[1], 4),
      Json(a[2], 4), Json(r.mean_final_speed_m_s, 4));
}

}  // namespace

StatusOr<RunRecorder> RunRecorder::Open(const Options& o) {
  const fs::path dir(o.run_dir);
  ASSIGN_OR_RETURN(MetricsCsv metrics,
                   MetricsCsv::Open((dir / "metrics.csv").string(), o.keep_through_iteration));
  RunRecorder r(o.run_dir, std::move(metrics));
  if (o.validation) {
    const std::string path = (dir / "validation.csv").string();
    RETURN_IF_ERROR(TruncateCsvAfterIteration(path, o.keep_through_iteration));
    std::error_code ec;
    const bool fresh = !fs::exists(path, ec) || fs::file_size(path, ec) == 0;
    r.validation_.reset(std::fopen(path.c_str(), "a"));
    if (r.validation_ == nullptr) return Status::Unavailable("{}: cannot open", path);
    if (fresh) std::fprintf(r.validation_.get(), "%s\n", kValidationHeader);
  }
  if (o.segments) {
    const std::string path = (dir / "segments.csv").string();
    r.segments_.reset(std::fopen(path.c_str(), "a"));
    if (r.segments_ == nullptr) return Status::Unavailable("{}: cannot open", path);
  }
  return r;
}

Status RunRecorder::Iteration(const dds::LearnerMetrics& m, double training_time_s,
                              const std::vector<SegmentKey>& batch) {
  RETURN_IF_ERROR(metrics_.Append(m, training_time_s));
  if (segments_ == nullptr) return Status::Ok();
  for (const SegmentKey& k : batch) {
    std::fprintf(segments_.get(), "%lld,%u,%u,%llu,%llu,%llu\n",
                 static_cast<long long>(m.iteration), k.actor_id, k.env_instance,
                 static_cast<unsigned long long>(k.seq),
                 static_cast<unsigned long long>(k.policy_version),
                 static_cast<unsigned long long>(k.incarnation));
  }
  if (std::fflush(segments_.get()) != 0) {
    return Status::Unavailable("{}: write failed", (fs::path(run_dir_) / "segments.csv").string());
  }
  return Status::Ok();
}

Status RunRecorder::Check(const CheckRecord& c) {
  const CriterionResult& r = c.r;
  const auto& a = r.mean_abs_final_angle_deg;
  std::fprintf(validation_.get(), "%lld,%lld,%.3f,%d,%d,%.6f,%.4f,%.4f,%.4f,%.4f,%d,%.4f\n",
               static_cast<long long>(c.iteration), static_cast<long long>(c.env_steps), c.wall_s,
               r.episodes, r.gave_up_early ? 1 : 0, r.success_rate, a[0], a[1], a[2],
               r.mean_final_speed_m_s, r.met ? 1 : 0, r.seconds);
  if (std::fflush(validation_.get()) != 0) {
    return Status::Unavailable("{}: write failed",
                               (fs::path(run_dir_) / "validation.csv").string());
  }
  return Status::Ok();
}

Status RunRecorder::Criterion(const config::StopAtCriterion& c, const CheckRecord& check,
                              const std::optional<CheckRecord>& best, double check_s,
                              bool resumed) const {
  const std::string best_json =
      best.has_value() ? fmt::format("{{\"iteration\": {}, \"env_steps\": {}, \"validation\": {}}}",
                                     best->iteration, best->env_steps, ValidationJson(c, best->r))
                       : std::string("null");
  const std::string json = fmt::format(
      "{{\n  \"met\": {},\n  \"iteration\": {},\n  \"env_steps\": {},\n"
      "  \"wall_time_s\": {},\n  \"training_time_s\": {},\n  \"resumed\": {},\n"
      "  \"check_time_s\": {},\n"
      "  \"validation\": {},\n"
      "  \"best\": {},\n"
      "  \"criterion\": {{\"min_success_rate\": {}, \"max_mean_abs_angle_deg\": {}, "
      "\"min_mean_speed_m_s\": {}, \"max_mean_speed_m_s\": {}, \"stop_success_rate\": {}}}\n}}\n",
      check.r.met, check.iteration, check.env_steps, Json(check.wall_s, 3),
      Json(check.training_s, 3), resumed, Json(check_s, 3), ValidationJson(c, check.r), best_json,
      c.min_success_rate(), c.max_mean_abs_angle_deg(), c.min_mean_speed_m_s(),
      c.max_mean_speed_m_s(), std::max(c.min_success_rate(), c.stop_success_rate()));
  return WriteFileAtomically((fs::path(run_dir_) / "criterion.json").string(), json);
}

std::optional<CheckRecord> RunRecorder::BestCompletedCheck() const {
  const std::string path = (fs::path(run_dir_) / "validation.csv").string();
  File f(std::fopen(path.c_str(), "r"));
  if (f == nullptr) return std::nullopt;
  std::optional<CheckRecord> best;
  char line[512];
  while (std::fgets(line, sizeof line, f.get()) != nullptr) {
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
  return best;
}

}  // namespace truav::learner
