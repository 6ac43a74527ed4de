// The learner's ExperienceSource in the distributed setting: segments streamed by actors
// (common/dds Segment), gathered until a batch of learn.num_envs segments is complete.
//
// A segment is used at most once and only when it fits the iteration:
//   - num_steps == steps (segment length), else dropped as wrong_shape;
//   - policy_version within [v - max_policy_lag, v] of the learner's policy version v, else
//     dropped as stale (older) or ahead (newer: produced by a policy of a previous learner
//     process, e.g. before a --resume);
//   - per stream (actor_id, env_instance, incarnation) each seq is used once: a seq already
//     admitted, or kSeqWindow or more below the stream's mark (its highest admitted seq), is
//     dropped as duplicate, a seq more than dds::kMaxSeqStep above the mark as seq_jump; a
//     stream's first segment may start anywhere (a resumed learner joins actors mid-stream). The
//     mark moves only for a segment that passes every check, and a seq below it that was never
//     admitted is still taken: one forged segment (a real stream's key, seq + kMaxSeqStep),
//     dropped or not, cannot shut the real stream out. At most kMaxStreams streams are
//     remembered (the least recently admitted go);
//   - its log_probs agree with the policy of its policy_version (recomputed on kCheckedSteps
//     random steps, within kLogProbTolerance nats), else dropped as logprob_mismatch: a segment
//     sampled by another policy than it claims (forged or replayed weights) never reaches PPO.
//     A version inside the lag bound whose policy this process never had (before a resume)
//     counts as stale.
// Segments that fit but are not needed for this batch are kept for the next one (and dropped
// there if they have become stale). Works over any dds::Source (Subscriber or InMemoryChannel).
//
// An actor whose segments keep being dropped for their policy (ahead, stale or log-prob mismatch)
// with none admitted for a while acts on weights the learner does not have (a forged or replayed
// weights sample, another learner on the run's tag): OffPolicyActors names it, so that the
// learner can announce its weights again in a way the actor adopts (learner_process.cc).
// Not thread-safe.
#pragma once

#include <atomic>
#include <bitset>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <random>
#include <string>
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
  // While a batch is incomplete, on_wait is called this often with report set (log line,
  // re-publish weights) ...
  dds::Duration wait_report_period = std::chrono::seconds(5);
  // ... and at least this often (a heartbeat on the metrics topic).
  dds::Duration heartbeat_period = std::chrono::seconds(2);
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
  bool report = false;           // a wait_report_period has passed (else only a heartbeat)
  bool nothing_arrived = false;  // report: no segment at all in the last wait_report_period
  // Why the batch is incomplete, for people: "64 segments dropped (log-prob mismatch 64), the
  // last from actor 0; have 0/64", "no segment received for 12 s; have 0/64".
  std::string reason;
  // The same without numbers or actors ("dropped: log-prob mismatch", "nothing received"): it
  // changes only when the kind of wait does.
  std::string cause;
};

class DdsExperienceSource final : public learner::ExperienceSource {
 public:
  static constexpr size_t kMaxStreams = 65536;
  // Seqs this far below a stream's mark are still taken when not admitted before.
  static constexpr size_t kSeqWindow = dds::kMaxSeqStep;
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

  bool stopped() const override { return stopped_; }
  std::vector<SegmentKey> LastBatchKeys() const override { return last_batch_; }
  const GatherCounters& counters() const { return counters_; }
  // When a segment of each actor was last received (steady clock of `clock`).
  const std::map<uint32_t, std::chrono::steady_clock::time_point>& last_heard() const {
    return last_heard_;
  }
  // Actors whose segments have been dropped for their policy (ahead, stale, log-prob mismatch)
  // for at least `period`, with none admitted since, as "actor 0 (log-prob mismatch)" for the
  // log. ForgetOffPolicy restarts every actor's count (after the learner re-announced).
  std::vector<std::pair<uint32_t, std::string>> OffPolicyActors(dds::Duration period) const;
  void ForgetOffPolicy();

 private:
  using StreamKey = std::tuple<uint32_t, uint32_t, uint64_t>;
  // Drops or keeps msg for version v (moves it into pending_ when it fits).
  void Admit(dds::Segment&& msg, uint64_t v);
  // False (and counted) when msg's seq was used already or jumps too far; changes nothing.
  bool SeqFits(const dds::Segment& msg);
  // Records msg's seq as used on its stream (msg was admitted).
  void MarkUsed(const dds::Segment& msg);
  // False when msg's log_probs disagree with the policy of its version (or it is unknown).
  bool LogProbsAgree(const dds::Segment& msg);
  // A segment of `actor` dropped for its policy (reason for the log).
  void PolicyDrop(uint32_t actor, const char* reason);
  // Why a batch waits, from the counts since `since` (WaitReport::reason and cause).
  void ExplainWait(const GatherCounters& since, double waited_s, WaitReport* r) const;

  struct Stream {
    uint64_t mark = 0;             // the highest admitted seq
    std::bitset<kSeqWindow> used;  // bit d: seq mark - d was admitted
    uint64_t last_admitted = 0;    // admission counter, for eviction
  };
  struct ActorTrack {
    // Segments dropped for their policy since the last admitted one, the first one's time and
    // the last one's reason.
    uint64_t policy_drops = 0;
    std::chrono::steady_clock::time_point first_drop{};
    const char* reason = "";
  };

  dds::Source<dds::Segment>* source_;
  GatherOptions options_;
  const dds::Clock* clock_;
  const std::atomic<bool>* stop_;
  std::function<void(const WaitReport&)> on_wait_;
  bool stopped_ = false;
  GatherCounters counters_;
  std::deque<dds::Segment> pending_;  // fitting segments not yet used
  std::map<StreamKey, Stream> streams_;
  uint64_t admitted_ = 0;
  std::map<uint32_t, ActorTrack> tracks_;
  uint32_t last_dropped_actor_ = 0;    // the actor of the last dropped segment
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
