#include "learner/metrics_csv.h"

#include <cinttypes>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/atomic_file.h"

namespace truav::learner {

std::string MetricsCsv::Header() {
  return "iteration,env_steps,policy_version,episodes,return_mean,return_std,return_min,"
         "return_max,episode_length_mean,survival_rate,policy_loss,value_loss,entropy,approx_kl,"
         "clip_fraction,explained_variance,learning_rate,env_steps_per_s,time_wait_s,"
         "time_update_s,time_dds_s,wall_time_s,training_time_s,actors_alive,segments_used,"
         "segments_dropped,timestamp_ns";
}

Status TruncateCsvAfterIteration(const std::string& path, int64_t iteration) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::Ok();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("{}: cannot open for reading", path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::string kept;
  size_t pos = 0;
  bool header = true, changed = false;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // a torn last line
      changed = true;
      break;
    }
    const std::string line = text.substr(pos, nl - pos + 1);
    pos = nl + 1;
    if (header) {
      kept += line;
      header = false;
      continue;
    }
    char* end = nullptr;
    const long long it = std::strtoll(line.c_str(), &end, 10);
    if (end == line.c_str() || *end != ',' || it > iteration) {
      changed = true;
      continue;
    }
    kept += line;
  }
  if (!changed) return Status::Ok();
  return WriteFileAtomically(path, kept);
}

std::string MetricsCsv::HeaderBeforeSurvivalRate() {
  std::string h = Header();
  const std::string now = ",survival_rate,";
  h.replace(h.find(now), now.size(), ",success_rate,");
  return h;
}

StatusOr<MetricsCsv> MetricsCsv::Open(const std::string& path, int64_t keep_through_iteration) {
  {
    // Checked before anything is dropped: a refused file is left as it was.
    std::ifstream in(path);
    std::string header;
    if (in && std::getline(in, header) && header == HeaderBeforeSurvivalRate()) {
      // The same columns under the old name of survival_rate: renamed, rows kept.
      std::string rest((std::istreambuf_iterator<char>(in)), {});
      in.close();
      RETURN_IF_ERROR(WriteFileAtomically(path, Header() + "\n" + rest));
    } else if (!header.empty() && header != Header()) {
      return Status::InvalidArgument(
          "{}: its header is not this learner's ({}); it was written by another version: move it "
          "aside to resume",
          path, Header());
    }
  }
  Status t = TruncateCsvAfterIteration(path, keep_through_iteration);
  if (!t.ok()) return t;
  FILE* f = std::fopen(path.c_str(), "a");
  if (f == nullptr) return Status::Unavailable("{}: cannot open for appending", path);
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

Status MetricsCsv::Append(const dds::LearnerMetrics& m, double training_time_s) {
  const int n = std::fprintf(
      f_,
      "%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64
      ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
      "%.9g,%.9g,%u,%" PRIu64 ",%" PRIu64 ",%" PRId64 "\n",
      m.iteration, m.env_steps, m.policy_version, m.episodes, m.return_mean, m.return_std,
      m.return_min, m.return_max, m.episode_length_mean, m.survival_rate, m.policy_loss,
      m.value_loss, m.entropy, m.approx_kl, m.clip_fraction, m.explained_variance, m.learning_rate,
      m.env_steps_per_s, m.time_wait_s, m.time_update_s, m.time_dds_s, m.wall_time_s,
      training_time_s, m.actors_alive, m.segments_used, m.segments_dropped, m.timestamp_ns);
  if (n < 0 || std::fflush(f_) != 0) return Status::Unavailable("{}: write failed", path_);
  return Status::Ok();
}

}  // namespace truav::learner
