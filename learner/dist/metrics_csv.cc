#include "learner/dist/metrics_csv.h"

#include <cinttypes>

namespace truav::dist {

std::string MetricsCsv::Header() {
  return "iteration,env_steps,policy_version,episodes,return_mean,return_std,return_min,"
         "return_max,episode_length_mean,success_rate,policy_loss,value_loss,entropy,approx_kl,"
         "clip_fraction,explained_variance,learning_rate,env_steps_per_s,time_wait_s,"
         "time_update_s,time_dds_s,wall_time_s,actors_alive,segments_used,segments_dropped,"
         "timestamp_ns";
}

StatusOr<MetricsCsv> MetricsCsv::Open(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "a");
  if (f == nullptr) return Status::Error(path + ": cannot open for appending");
  std::fseek(f, 0, SEEK_END);
  if (std::ftell(f) == 0) {
    std::fprintf(f, "%s\n", Header().c_str());
    std::fflush(f);
  }
  return MetricsCsv(path, f);
}

MetricsCsv::~MetricsCsv() {
  if (f_ != nullptr) std::fclose(f_);
}

Status MetricsCsv::Append(const dds::LearnerMetrics& m) {
  const int n = std::fprintf(
      f_,
      "%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64
      ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
      "%.9g,%u,%" PRIu64 ",%" PRIu64 ",%" PRId64 "\n",
      m.iteration, m.env_steps, m.policy_version, m.episodes, m.return_mean, m.return_std,
      m.return_min, m.return_max, m.episode_length_mean, m.success_rate, m.policy_loss,
      m.value_loss, m.entropy, m.approx_kl, m.clip_fraction, m.explained_variance,
      m.learning_rate, m.env_steps_per_s, m.time_wait_s, m.time_update_s, m.time_dds_s,
      m.wall_time_s, m.actors_alive, m.segments_used, m.segments_dropped, m.timestamp_ns);
  if (n < 0 || std::fflush(f_) != 0) return Status::Error(path_ + ": write failed");
  return Status::Ok();
}

}  // namespace truav::dist
