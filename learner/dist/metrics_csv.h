// <run-dir>/metrics.csv: one row of LearnerMetrics per iteration. The header is written when the
// file is new or empty; an existing file (a resumed run) is appended to.
#pragma once

#include <cstdio>
#include <string>

#include "common/dds/messages.h"
#include "common/status.h"

namespace truav::dist {

class MetricsCsv {
 public:
  // Opens (creates) path for appending. Error when it cannot be opened.
  static StatusOr<MetricsCsv> Open(const std::string& path);
  MetricsCsv(MetricsCsv&& other) noexcept : path_(std::move(other.path_)), f_(other.f_) {
    other.f_ = nullptr;
  }
  MetricsCsv& operator=(MetricsCsv&&) = delete;
  ~MetricsCsv();

  // Appends one row and flushes it to the OS (a killed learner leaves whole rows).
  Status Append(const dds::LearnerMetrics& m);
  // The header line (without '\n').
  static std::string Header();

 private:
  MetricsCsv(std::string path, FILE* f) : path_(std::move(path)), f_(f) {}
  std::string path_;
  FILE* f_ = nullptr;
};

}  // namespace truav::dist
