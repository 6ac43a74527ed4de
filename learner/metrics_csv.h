// <run-dir>/metrics.csv: one row of LearnerMetrics per iteration, plus training_time_s (the
// learner wall time summed over every process of the run, which wall_time_s, this process's own
// time, is not). The header is written when the file is new or empty; an existing file (a resumed
// run) is appended to, after the rows of the iterations the resumed learner will redo have been
// dropped, and must have this header (a file written by an older learner, without
// training_time_s, is refused rather than given rows of another width; one whose only difference
// is survival_rate's old name, success_rate, is renamed).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "common/dds/messages.h"
#include "common/status.h"

namespace truav::learner {

// Drops the rows of a CSV with a header whose first column, an iteration, is above `iteration`,
// and a torn last line (a learner killed mid-write), rewriting it atomically. A missing file is
// left missing.
Status TruncateCsvAfterIteration(const std::string& path, int64_t iteration);

class MetricsCsv {
 public:
  // Opens (creates) path for appending, first dropping every row whose iteration (the first
  // column) is above `keep_through_iteration` and any torn last line. Error when it cannot be
  // opened or rewritten, or when its header is not Header().
  static StatusOr<MetricsCsv> Open(const std::string& path, int64_t keep_through_iteration);
  MetricsCsv(MetricsCsv&& other) noexcept : path_(std::move(other.path_)), f_(other.f_) {
    other.f_ = nullptr;
  }
  MetricsCsv& operator=(MetricsCsv&&) = delete;
  ~MetricsCsv();

  // Appends one row and flushes it to the OS (a killed learner leaves whole rows).
  // `training_time_s`: the learner wall time of the whole run at this iteration.
  Status Append(const dds::LearnerMetrics& m, double training_time_s);
  // The header line (without '\n').
  static std::string Header();
  // The header of learners that named survival_rate success_rate: such a file is accepted, its
  // header rewritten to Header().
  static std::string HeaderBeforeSurvivalRate();

 private:
  MetricsCsv(std::string path, FILE* f) : path_(std::move(path)), f_(f) {}
  std::string path_;
  FILE* f_ = nullptr;
};

}  // namespace truav::learner
