// The learner's ExperienceSource in the distributed setting: segments streamed by actors
// (common/dds Segment), gathered until a batch of learn.num_envs segments is complete.
//
// A segment is used at most once and only when it fits the iteration:
//   - num_steps == steps (segment length), else dropped as wrong_shape;
//   - policy_version within [v - max_policy_lag, v] of the learner's policy version v, else
//     dropped as stale (older) or ahead (newer: produced by a policy of a previous learner
//     process, e.g. before a --resume);
//   - (actor_id, env_instance, seq) never seen before: per stream only a seq greater than the
//     last one used is accepted, else dropped as duplicate.
// Segments that fit but are not needed for this batch are kept for the next one (and dropped
// there if they have become stale). Works over any dds::Source (Subscriber or InMemoryChannel).
// Not thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "common/dds/messages.h"
#include "common/dds/transport.h"
#include "learner/experience_source.h"

namespace truav::dist {

struct GatherOptions {
  int num_segments = 1;    // segments per batch (learn.num_envs)
  int steps = 1;           // steps per segment (learn.steps_per_rollout)
  int max_policy_lag = 0;  // dist.max_policy_lag
  // While a batch is incomplete, on_wait is called this often (log line, re-publish weights).
  dds::Duration wait_report_period = std::chrono::seconds(5);
};

// Cumulative counts since construction.
struct GatherCounters {
  uint64_t received = 0;     // segments taken from the source
  uint64_t used = 0;
  uint64_t stale = 0;
  uint64_t ahead = 0;
  uint64_t duplicate = 0;
  uint64_t wrong_shape = 0;
  uint64_t dropped() const { return stale + ahead + duplicate + wrong_shape; }
};

// Passed to on_wait while a batch is incomplete.
struct WaitReport {
  int have = 0, need = 0;          // segments gathered so far / needed
  double waited_s = 0;             // since Collect started
  bool nothing_arrived = false;    // no segment at all in the last wait_report_period
};

// Where a segment of the last batch came from.
struct SegmentKey {
  uint32_t actor_id = 0, env_instance = 0;
  uint64_t seq = 0, policy_version = 0;
};

class DdsExperienceSource final : public learner::ExperienceSource {
 public:
  // `segments`, `clock` and `stop` must outlive this object. Collect returns an error (and
  // stopped() is true) as soon as *stop is set.
  DdsExperienceSource(dds::Source<dds::Segment>* segments, const GatherOptions& options,
                      const dds::Clock* clock, const std::atomic<bool>* stop,
                      std::function<void(const WaitReport&)> on_wait = {});

  // Gathers options.num_segments segments that fit policy.version() (see above) into *out,
  // segment s = the s-th accepted, expanded to SegmentBatch rows (compact final_obs to per-row,
  // next_obs to last_obs). Errors: the source failed, *stop was set, or the batch fails
  // SegmentBatch::Validate.
  Status Collect(const learner::Policy& policy, learner::SegmentBatch* out) override;

  bool stopped() const { return stopped_; }
  const GatherCounters& counters() const { return counters_; }
  const std::vector<SegmentKey>& last_batch() const { return last_batch_; }
  // When a segment of each actor was last received (steady clock of `clock`).
  const std::map<uint32_t, std::chrono::steady_clock::time_point>& last_heard() const {
    return last_heard_;
  }

 private:
  // Drops or keeps msg for version v (moves it into pending_ when it fits).
  void Admit(dds::Segment&& msg, uint64_t v);

  dds::Source<dds::Segment>* source_;
  GatherOptions options_;
  const dds::Clock* clock_;
  const std::atomic<bool>* stop_;
  std::function<void(const WaitReport&)> on_wait_;
  bool stopped_ = false;
  GatherCounters counters_;
  std::deque<dds::Segment> pending_;  // fitting segments not yet used
  std::map<std::pair<uint32_t, uint32_t>, uint64_t> last_seq_;  // per (actor, instance) used/pending
  std::map<uint32_t, std::chrono::steady_clock::time_point> last_heard_;
  std::vector<SegmentKey> last_batch_;
  std::vector<dds::Segment> taken_;
};

// Writes segment `msg` (num_steps == out->steps) into slot `s` of *out (sized by Resize) and
// appends its episodes. Episode i ends at the i-th flagged step; terminated = that flag.
void ExpandSegment(const dds::Segment& msg, int s, learner::SegmentBatch* out);

}  // namespace truav::dist
