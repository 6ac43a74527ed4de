// A constant-valued segment for throughput measurements, shared by the DDS benchmark and the
// cross-process test peer (neither links GoogleTest).
#pragma once

#include <cstdint>

#include "common/dds/messages.h"

namespace truav::dds::testing {

// A segment of T steps with constant values and one truncation at the end, for throughput
// measurements (the benchmark and the cross-process peer).
inline Segment MakeUniformSegment(uint32_t T, uint64_t seq) {
  Segment s;
  s.incarnation = 1;
  s.actor_id = 1;
  s.policy_version = 1;
  s.seq = seq;
  s.num_steps = T;
  s.obs.assign(T * kObsDim, 0.25f);
  s.actions.assign(T * kActDim, 0.5f);
  s.log_probs.assign(T, -1.0f);
  s.rewards.assign(T, 1.0f);
  s.step_flags.assign(T, 0);
  s.step_flags[T - 1] = kStepTruncated;
  s.final_obs.assign(kObsDim, 0.125f);
  s.next_obs.assign(kObsDim, 0.0f);
  s.episode_returns = {float(T)};
  s.episode_lengths = {T};
  s.episode_success = {1};
  return s;
}

}  // namespace truav::dds::testing
