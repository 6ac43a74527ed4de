// Whether a process runs, for the tests of process supervision (here and in tests/dist).
#pragma once

#include <sys/types.h>

#include <fstream>
#include <string>

namespace truav::testing {

// True while process `pid` exists and is not a zombie (from /proc/<pid>/stat), so that a child
// reparented to an init that reaps late counts as gone.
inline bool ProcessAlive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

}  // namespace truav::testing
