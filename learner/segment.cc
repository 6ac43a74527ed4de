#include "learner/segment.h"

#include <cmath>
#include <string>

namespace truav::learner {
namespace {

template <class T>
bool Finite(const std::vector<T>& v) {
  for (const T& x : v) {
    if (!std::isfinite(static_cast<double>(x))) return false;
  }
  return true;
}

}  // namespace

void SegmentBatch::Resize(int s, int t) {
  num_segments = s;
  steps = t;
  const size_t n = static_cast<size_t>(s) * t;
  obs.resize(n * policy::kObsDim);
  actions.resize(n * policy::kActDim);
  log_prob.resize(n);
  reward.resize(n);
  terminated.resize(n);
  truncated.resize(n);
  final_obs.resize(n * policy::kObsDim);
  last_obs.resize(static_cast<size_t>(s) * policy::kObsDim);
  policy_version.resize(s);
  episodes.clear();
}

Status SegmentBatch::Validate() const {
  if (num_segments < 1 || steps < 1) {
    return Status::InvalidArgument("segment batch: needs >= 1 segment of >= 1 step (got {} x {})",
                                   num_segments, steps);
  }
  const size_t n = static_cast<size_t>(rows());
  struct Check {
    const char* name;
    size_t size, expected;
    bool finite;
  };
  const Check checks[] = {
      {"obs", obs.size(), n * policy::kObsDim, Finite(obs)},
      {"actions", actions.size(), n * policy::kActDim, Finite(actions)},
      {"log_prob", log_prob.size(), n, Finite(log_prob)},
      {"reward", reward.size(), n, Finite(reward)},
      {"terminated", terminated.size(), n, true},
      {"truncated", truncated.size(), n, true},
      {"final_obs", final_obs.size(), n * policy::kObsDim, Finite(final_obs)},
      {"last_obs", last_obs.size(), static_cast<size_t>(num_segments) * policy::kObsDim,
       Finite(last_obs)},
      {"policy_version", policy_version.size(), static_cast<size_t>(num_segments), true},
  };
  for (const Check& c : checks) {
    if (c.size != c.expected) {
      return Status::InvalidArgument("segment batch: {}: size {}, expected {}", c.name, c.size,
                                     c.expected);
    }
    if (!c.finite) return Status::InvalidArgument("segment batch: {}: not finite", c.name);
  }
  return Status::Ok();
}

}  // namespace truav::learner
