// Helpers for the distributed-run tests: temporary run directories, small configs derived from
// tests/dist/small.pbtxt, the built programs as supervised child processes (proc::Supervisor:
// logs to files, always killed on destruction), and readers for metrics.csv / segments.csv.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/proc/supervisor.h"
#include "tests/common/temp_dir.h"

namespace truav::learner::testing {

namespace fs = std::filesystem;

// A fresh directory of the test's own, removed on destruction.
using ::truav::testing::TempDir;

// Writes <dir>/config.pbtxt: base tests/dist/small.pbtxt plus `overrides` (text format).
inline std::string WriteConfig(const TempDir& dir, const std::string& overrides = "") {
  const std::string path = dir / "test_config.pbtxt";
  std::ofstream(path) << "base: \"" << TRUAV_DIST_TEST_CONFIG << "\"\n" << overrides;
  return path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Rows of a CSV with a header line, as column -> value text.
inline std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) continue;  // a line being written
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

// One line of <run-dir>/segments.csv (learner --record-segments).
struct UsedSegment {
  long long iteration;
  unsigned actor_id, env_instance;
  unsigned long long seq, policy_version, incarnation;
};
inline std::vector<UsedSegment> ReadAudit(const std::string& path) {
  std::vector<UsedSegment> out;
  std::ifstream in(path);
  UsedSegment u;
  char c;
  while (in >> u.iteration >> c >> u.actor_id >> c >> u.env_instance >> c >> u.seq >> c >>
         u.policy_version >> c >> u.incarnation) {
    out.push_back(u);
  }
  return out;
}

// A time bound of a test, multiplied by TRUAV_TIME_SCALE (a positive integer; deploy/test.sh sets
// it for sanitizer builds, which run several times slower). 1 when unset.
inline std::chrono::milliseconds Scaled(std::chrono::milliseconds d) {
  const char* env = std::getenv("TRUAV_TIME_SCALE");
  const long scale = env != nullptr ? std::strtol(env, nullptr, 10) : 1;
  return d * std::max(1L, scale);
}

// Polls pred every 50 ms until it holds or timeout passes; returns its last value.
inline bool WaitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

// The programs under test.
inline std::vector<std::string> Learner(const std::string& config, const std::string& run_dir,
                                        int domain, const std::string& tag) {
  return {TRUAV_LEARNER_BIN,      "--config", config, "--run-dir",        run_dir, "--domain",
          std::to_string(domain), "--tag",    tag,    "--record-segments"};
}
inline std::vector<std::string> Actor(const std::string& config, int id, int domain,
                                      const std::string& tag) {
  return {TRUAV_ACTOR_BIN,        "--config", config, "--actor-id", std::to_string(id), "--domain",
          std::to_string(domain), "--tag",    tag};
}

// Waits for the named child to exit by itself; its exit code, or -1 after timeout.
inline int WaitExit(proc::Supervisor& sup, const std::string& name,
                    std::chrono::milliseconds timeout) {
  int code = -1;
  WaitFor(
      [&] {
        for (const proc::ChildEvent& e : sup.Poll()) {
          if (e.name == name) code = e.signaled ? 128 + e.signal : e.exit_code;
        }
        return code != -1;
      },
      timeout);
  return code;
}

// Sends SIGTERM and returns the exit code (-1 if it had to be killed).
inline int Terminate(proc::Supervisor& sup, const std::string& name,
                     std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  for (const proc::ChildEvent& e : sup.Stop({name}, SIGTERM, timeout)) {
    if (e.signaled) return e.signal == SIGKILL ? -1 : 128 + e.signal;
    return e.exit_code;
  }
  return -2;  // was not running
}

}  // namespace truav::learner::testing
