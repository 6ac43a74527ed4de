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
#include "tests/common/test_support.h"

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

using ::truav::testing::ReadCsv;
using ::truav::testing::ReadText;
using ::truav::testing::Scaled;
// Every time bound of these tests is multiplied by TRUAV_TIME_SCALE.
using ::truav::testing::WaitFor;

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

// Waits for the named child to exit by itself; its exit code, or -1 after Scaled(timeout).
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

// Sends SIGTERM and returns the exit code (-1 if it had to be killed after Scaled(timeout)).
inline int Terminate(proc::Supervisor& sup, const std::string& name,
                     std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  for (const proc::ChildEvent& e : sup.Stop({name}, SIGTERM, Scaled(timeout))) {
    if (e.signaled) return e.signal == SIGKILL ? -1 : 128 + e.signal;
    return e.exit_code;
  }
  return -2;  // was not running
}

}  // namespace truav::learner::testing
