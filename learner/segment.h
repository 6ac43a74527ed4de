// The experience the learner trains on: num_segments streams of `steps` consecutive environment
// steps each, gathered by a policy of a known version. This is the layout an actor sends over the
// wire, so every field is explicit. Arrays are segment-major then time: step t of segment s is
// row k = s * steps + t.
#pragma once

#include <cstdint>
#include <vector>

#include "common/policy/dims.h"
#include "common/policy/rollout.h"
#include "common/status.h"

namespace truav::learner {

// An episode that ended inside the batch, for progress reports.
using EpisodeSummary = policy::EpisodeEnd;

struct SegmentBatch {
  int num_segments = 0;
  int steps = 0;
  std::vector<double> obs;  // rows x policy::kObsDim: the observation acted on
  std::vector<double>
      actions;  // rows x policy::kActDim: the Gaussian sample as drawn (NOT clipped)
  std::vector<double> log_prob;     // rows: behaviour policy's log-density of `actions`
  std::vector<double> reward;       // rows: Eq. 11 reward of the step
  std::vector<uint8_t> terminated;  // rows: the episode ended by a crash: no bootstrap
  std::vector<uint8_t> truncated;   // rows: the episode reached its step limit: bootstrap
  std::vector<double>
      final_obs;                 // rows x policy::kObsDim: last observation where truncated, else 0
  std::vector<double> last_obs;  // num_segments x policy::kObsDim: observation after the last step
  std::vector<uint64_t> policy_version;  // num_segments: version that acted in the segment
  std::vector<EpisodeSummary> episodes;  // episodes that ended in this batch

  int rows() const { return num_segments * steps; }
  // Sizes every array for S segments of T steps (episodes cleared).
  void Resize(int num_segments, int steps);
  // Ok when every array has the size Resize gives and every number is finite; for data that
  // crosses a boundary (e.g. from the network). The message names the first bad field.
  Status Validate() const;
};

}  // namespace truav::learner
