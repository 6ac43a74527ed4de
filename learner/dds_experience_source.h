// The learner's ExperienceSource in the distributed setting: segments streamed by actors
// (common/dds Segment), gathered until a batch of learn.num_envs segments is complete.
//
// A segment is used at most once and only when it fits the iteration:
//   - num_steps == steps (segment length), else dropped as wrong_shape;
//   - policy_version within [v - max_policy_lag, v] of the learner's policy version v, else
//     dropped as stale (older) or ahead (newer: produced by a policy of a previous learner
//     process, e.g. before a --resume);
//   - per stream (actor_id, env_instance, incarnation) the seq advances: a seq at or below the
//     stream's last one is dropped as duplicate, a seq more than dds::kMaxSeqStep above it as
//     seq_jump (and does not move the stream's mark, so one forged segment cannot shut a real
//     stream out); a stream's first segment may start anywhere (a resumed learner joins actors
//     mid-stream). At most kMaxStreams streams are remembered (the least recently heard go);
//   - its log_probs agree with the policy of its policy_version (recomputed on kCheckedSteps
//     random steps, within kLogProbTolerance nats), else dropped as logprob_mismatch: a segment
//     sampled by another policy than it claims (forged or replayed weights) never reaches PPO.
//     A version inside the lag bound whose policy this process never had (before a resume)
//     counts as stale.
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
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "common/dds/messages.h"
#include "common/dds/transport.h"
#include "common/policy/policy.h"
#include "learner/experience_source.h"

namespace truav::learner {

struct GatherOptions {
  int num_segments = 1;    // segments per batch (learn.num_envs)
  int steps = 1;           // steps per segment (learn.steps_per_rollout)
  int max_policy_lag = 0;  // dist.max_policy_lag
  // While a batch is incomplete, on_wait is called this often (log line, re-publish weights).
  dds::Duration wait_report_period = std::chrono::seconds(5);
};

// Cumulative counts since construction.
struct GatherCounters {
  uint64_t received = 0;  // segments taken from the source
  uint64_t used = 0;
  uint64_t stale = 0;
  uint64_t ahead = 0;
  uint64_t duplicate = 0;
  uint64_t seq_jump = 0;
  uint64_t wrong_shape = 0;
  uint64_t logprob_mismatch = 0;
  uint64_t dropped() const {
    return stale + ahead + duplicate + seq_jump + wrong_shape + logprob_mismatch;
  }
};

// Passed to on_wait while a batch is incomplete.
struct WaitReport {
  int have = 0, need = 0;        // segments gathered so far / needed
  double waited_s = 0;           // since Collect started
  bool nothing_arrived = false;  // no segment at all in the last wait_report_period
};

// Where a segment of the last batch came from.
struct SegmentKey {
  uint32_t actor_id = 0, env_instance = 0;
  uint64_t seq = 0, policy_version = 0, incarnation = 0;
};

class DdsExperienceSource final : public learner::ExperienceSource {
 public:
  static constexpr size_t kMaxStreams = 65536;
  static constexpr int kCheckedSteps = 16;
  static constexpr double kLogProbTolerance = 1e-2;

  // `segments`, `clock` and `stop` must outlive this object. Collect returns an error (and
  // stopped() is true) as soon as *stop is set.
  DdsExperienceSource(dds::Source<dds::Segment>* segments, const GatherOptions& options,
                      const dds::Clock* clock, const std::atomic<bool>* stop,
                      std::function<void(const WaitReport&)> on_wait = {});

  // Gathers options.num_segments segments that fit policy.version() (see above) into *out,
  // segment s = the s-th accepted, expanded to SegmentBatch rows (compact final_obs to per-row,
  // next_obs to last_obs). Errors: the source failed, *stop was set, or the batch fails
  // SegmentBatch::Validate.
  Status Collect(const policy::Policy& policy, learner::SegmentBatch* out) override;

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
  // False (and counted) when msg's seq does not advance its stream properly; else moves the mark.
  bool AdvanceStream(const dds::Segment& msg);
  // False when msg's log_probs disagree with the policy of its version (or it is unknown).
  bool LogProbsAgree(const dds::Segment& msg);

  struct Stream {
    uint64_t last_seq = 0;
    uint64_t last_heard = 0;  // admission counter, for eviction
  };

  dds::Source<dds::Segment>* source_;
  GatherOptions options_;
  const dds::Clock* clock_;
  const std::atomic<bool>* stop_;
  std::function<void(const WaitReport&)> on_wait_;
  bool stopped_ = false;
  GatherCounters counters_;
  std::deque<dds::Segment> pending_;  // fitting segments not yet used
  std::map<std::tuple<uint32_t, uint32_t, uint64_t>, Stream> streams_;
  uint64_t admitted_ = 0;
  std::deque<policy::Policy> recent_;  // the policies of the last max_policy_lag + 1 versions
  std::mt19937_64 pick_{std::random_device{}()};
  std::vector<double> check_obs_, check_act_, check_lp_;
  std::vector<int> check_steps_;
  std::map<uint32_t, std::chrono::steady_clock::time_point> last_heard_;
  std::vector<SegmentKey> last_batch_;
  std::vector<dds::Segment> taken_;
};

// Writes segment `msg` (num_steps == out->steps) into slot `s` of *out (sized by Resize) and
// appends its episodes. Episode i ends at the i-th flagged step; terminated = that flag.
void ExpandSegment(const dds::Segment& msg, int s, learner::SegmentBatch* out);

}  // namespace truav::learner
