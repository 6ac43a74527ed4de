// What many tests share and nothing of the product: degrees, file and CSV readers, and waits
// that poll a condition within a time bound scaled by TRUAV_TIME_SCALE (deploy/test.sh sets it
// for the sanitizer builds, which run several times slower). Header-only, no dependencies beyond
// the standard library and GoogleTest.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/common/temp_dir.h"

namespace truav::testing {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;  // one degree (rad)

// The whole content of a file ("" when it cannot be read).
inline std::string ReadText(const std::string& path) { return ReadFileText(path); }

// Rows of a CSV with a header line, as column -> value text. A line with another number of cells
// than the header is left out: a line being written (a file a running program appends to), or,
// with `complete`, a test failure naming it.
inline std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path,
                                                               bool complete = false) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      if (complete)
        ADD_FAILURE() << path << ": " << cells.size() << " cells, not " << header.size() << ": "
                      << line;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

// TRUAV_TIME_SCALE, a positive integer (1 when unset). Anything else fails the test that asks,
// naming the value, and counts as 1.
inline int TimeScale() {
  const char* s = std::getenv("TRUAV_TIME_SCALE");
  if (s == nullptr || *s == '\0') return 1;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (*end != '\0' || v < 1 || v > 1000) {
    ADD_FAILURE() << "TRUAV_TIME_SCALE must be a positive integer (got '" << s << "')";
    return 1;
  }
  return static_cast<int>(v);
}

// A time bound of the suite, times TRUAV_TIME_SCALE.
template <class Rep, class Period>
std::chrono::milliseconds Scaled(std::chrono::duration<Rep, Period> bound) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(bound) * TimeScale();
}

// Polls pred every `every` until it holds or Scaled(timeout) passes; returns its last value.
inline bool WaitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout,
                    std::chrono::milliseconds every = std::chrono::milliseconds(50)) {
  const auto deadline = std::chrono::steady_clock::now() + Scaled(timeout);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(every);
  }
  return true;
}

}  // namespace truav::testing
