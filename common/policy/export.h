// A trained policy as one dependency-free C++17 header for flight software: constexpr float
// weights of the observation normaliser and the policy network, and
//   void Throttles(const float obs[12], float throttle[4]) noexcept
// the deterministic policy (the action means, clipped) mapped to throttles in [0, 1]: no Eigen,
// no heap, no exceptions, no library at all. truav-export writes it.
#pragma once

#include <string>

#include "common/policy/policy.h"
#include "common/status.h"

namespace truav::policy {

struct ExportInfo {
  std::string name_space = "truav_policy";  // the header's namespace, a C++ identifier
  std::string source;                       // where the policy came from, for the comment
  double max_thrust_n = 0;                  // per motor, for the comment (0: not stated)
};

// The header's text. Error for a namespace that is not a C++ identifier.
StatusOr<std::string> ExportHeader(const Policy& policy, const ExportInfo& info);

}  // namespace truav::policy
