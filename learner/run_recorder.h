// The files a training run writes into its run directory, owned by one object for the run's
// length: metrics.csv (one row per iteration), validation.csv (one row per criterion check),
// segments.csv (the key of every segment used, when asked) and criterion.json (the verdict of
// the run's criterion). Every file is closed when the recorder goes, on every path out of the
// loop. A resumed run's rows past its checkpoint are dropped on opening (it redoes them). Not
// thread-safe.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/messages.h"
#include "common/status.h"
#include "learner/criterion.h"
#include "learner/experience_source.h"
#include "learner/metrics_csv.h"
#include "truav/dist.pb.h"

namespace truav::learner {

// One criterion check and when it ran.
struct CheckRecord {
  CriterionResult r;
  int64_t iteration = 0, env_steps = 0;
  double wall_s = 0;      // this process's time at the check
  double training_s = 0;  // the run's training time at the check, over every process
};

class RunRecorder {
 public:
  struct Options {
    std::string run_dir;                 // must exist
    int64_t keep_through_iteration = 0;  // the learner's iteration: later rows are dropped
    bool validation = false;             // the run checks a criterion: validation.csv
    bool segments = false;               // segments.csv
  };
  // Opens (creates) the files. Errors name the file: it cannot be opened or rewritten, or
  // metrics.csv has another learner's header (MetricsCsv::Open).
  static StatusOr<RunRecorder> Open(const Options& options);

  RunRecorder(RunRecorder&&) noexcept = default;
  RunRecorder& operator=(RunRecorder&&) = delete;

  // One iteration: its metrics.csv row (with the run's training time) and, with segments.csv,
  // the keys of its batch. Each row is flushed to the OS.
  Status Iteration(const dds::LearnerMetrics& m, double training_time_s,
                   const std::vector<SegmentKey>& batch);
  // One criterion check's validation.csv row. Requires options.validation.
  Status Check(const CheckRecord& check);
  // criterion.json, rewritten atomically: whether the criterion was met, when, with what (the
  // check that met it, or the last), and the best completed check. A non-finite statistic is
  // written as null, so the file is always valid JSON.
  Status Criterion(const config::StopAtCriterion& criterion, const CheckRecord& check,
                   const std::optional<CheckRecord>& best, double check_s, bool resumed) const;
  // The completed check (not given up early) with the fewest failures in validation.csv (the
  // earliest of equals), or none: what a resumed run must beat.
  std::optional<CheckRecord> BestCompletedCheck() const;

  const std::string& run_dir() const { return run_dir_; }

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  using File = std::unique_ptr<std::FILE, Close>;
  RunRecorder(std::string run_dir, MetricsCsv metrics)
      : run_dir_(std::move(run_dir)), metrics_(std::move(metrics)) {}

  std::string run_dir_;
  MetricsCsv metrics_;
  File validation_, segments_;
};

}  // namespace truav::learner
