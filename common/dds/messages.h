// The C++ view of truav's DDS wire contract (idl/truav_msgs.idl). These plain structs are what the
// actor, learner and monitor code handle; common/dds converts them to and from the idlc-generated
// C types, stamps the schema version, sizes and run tag on the way out, and validates all of it on
// the way in (common/dds/validate.h). Fields mirror the IDL; see there for their meaning.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/sim/batch_env.h"
#include "common/status.h"

namespace truav::dds {

inline constexpr uint32_t kSchemaVersion = 1;  // == truav_msg_SCHEMA_VERSION
inline constexpr int kObsDim = sim::kObsDim;   // == truav_msg_OBS_DIM (static_assert in wire.cc)
inline constexpr int kActDim = sim::kActDim;   // == truav_msg_ACT_DIM

// Segment::step_flags values (at most one per step).
inline constexpr uint8_t kStepTerminated = 1;  // terminal state: no bootstrap
inline constexpr uint8_t kStepTruncated =
    2;  // cut at the step limit alive: bootstrap from final_obs

// Limits a receiver enforces beyond the IDL (a sample over them is rejected as kSizes).
inline constexpr uint32_t kMaxSegmentSteps = 65536;
inline constexpr size_t kMaxPolicyBytes = 64u << 20;  // 64 MiB
inline constexpr size_t kMaxRunTagLength = 64;        // == truav_msg_RUN_TAG_MAX
inline constexpr size_t kMaxHostLength = 255;         // == truav_msg_HOST_MAX
inline constexpr size_t kMaxWaitReasonLength = 255;   // == truav_msg_WAIT_REASON_MAX

// Actor -> learner. num_steps = T; arrays are row-major per step.
struct Segment {
  uint32_t actor_id = 0;
  uint32_t env_instance = 0;
  uint64_t policy_version = 0;
  uint64_t seq = 0;                     // per (actor_id, env_instance, incarnation): 0, 1, ...
  uint32_t num_steps = 0;               // T
  std::vector<double> obs;              // T x kObsDim: what the policy acted on
  std::vector<double> actions;          // T x kActDim: as sampled (before clipping)
  std::vector<double> log_probs;        // T: behaviour log-probabilities
  std::vector<double> rewards;          // T
  std::vector<uint8_t> step_flags;      // T: 0, kStepTerminated or kStepTruncated
  std::vector<double> final_obs;        // (#truncated steps) x kObsDim, in step order
  std::vector<double> next_obs;         // kObsDim: observation after the last step
  std::vector<double> episode_returns;  // per episode ended in this segment
  std::vector<uint32_t> episode_lengths;
  std::vector<uint8_t> episode_success;  // 0 or 1
  int64_t timestamp_ns = 0;              // Unix ns; 0 = filled in by Publisher
  uint64_t incarnation = 0;              // random, non-zero, per actor process
};

// Learner -> actors. policy is opaque bytes (a serialised Protobuf policy); checksum is
// Checksum64(policy); 0 = filled in by Publisher.
struct PolicyWeights {
  uint64_t version = 0;
  uint64_t iteration = 0;
  std::string policy;
  uint64_t checksum = 0;
  int64_t timestamp_ns = 0;
  uint64_t learner_session = 0;  // random, non-zero, per learner process start
};

// Actor -> monitor (and learner), keyed by actor_id.
struct ActorStatus {
  uint32_t actor_id = 0;
  std::string host;
  int32_t pid = 0;
  uint32_t num_envs = 0;
  double env_steps_per_s = 0;
  uint64_t env_steps = 0;
  uint64_t episodes = 0;
  uint64_t segments_sent = 0;
  uint64_t policy_version = 0;
  uint32_t return_count = 0;  // episodes in the return window; 0 = no statistics yet
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;
  double episode_length_mean = 0;
  // Share of those episodes that survived to their step limit (not crashed); on the wire as
  // success_rate (idl/truav_msgs.idl).
  double survival_rate = 0;
  uint64_t messages_rejected = 0;  // weights_invalid + weights_undecodable + weights_not_newer
  int64_t timestamp_ns = 0;
  uint64_t weights_invalid = 0, weights_undecodable = 0, weights_not_newer = 0;
  uint64_t segments_failed = 0;
};

// Learner -> monitor, one per iteration, keyed by run tag, and while a batch waits a heartbeat
// every few seconds: the latest iteration's sample with the counters current and wait_reason /
// wait_s set. All values must be finite.
struct LearnerMetrics {
  uint64_t iteration = 0;
  uint64_t env_steps = 0;
  uint64_t policy_version = 0;
  uint64_t episodes = 0;
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;
  double episode_length_mean = 0;
  // Share of the batch's ended episodes that survived to their step limit (not crashed); on the
  // wire as success_rate (idl/truav_msgs.idl).
  double survival_rate = 0;
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;
  double learning_rate = 0;
  double env_steps_per_s = 0;
  double time_wait_s = 0, time_update_s = 0, time_dds_s = 0;
  double wall_time_s = 0;
  uint32_t actors_alive = 0;
  uint64_t segments_used = 0;
  uint64_t segments_dropped = 0;  // the sum of the segments_* counts below
  int64_t timestamp_ns = 0;
  uint64_t segments_invalid = 0, segments_stale = 0, segments_ahead = 0, segments_duplicate = 0,
           segments_seq_jump = 0, segments_wrong_shape = 0, segments_logprob_mismatch = 0;
  uint64_t status_invalid = 0;
  std::string wait_reason;  // empty unless waiting (at most kMaxWaitReasonLength bytes are sent)
  double wait_s = 0;        // how long the learner has waited for this batch
};

// A stream's seq may advance by at most this much from one accepted segment to the next.
inline constexpr uint64_t kMaxSeqStep = 1024;  // == truav_msg_MAX_SEQ_STEP

// FNV-1a 64 of bytes: PolicyWeights.checksum.
uint64_t Checksum64(std::string_view bytes);

// A run tag is [A-Za-z0-9_]{1,64}; it becomes part of every topic name.
Status CheckRunTag(std::string_view run_tag);

// The four topics of a run.
enum class TopicKind { kSegments, kWeights, kActorStatus, kLearnerMetrics };
// "truav/<run_tag>/segments", ".../weights", ".../actor_status", ".../learner_metrics".
std::string TopicName(std::string_view run_tag, TopicKind kind);
const char* TopicKindName(TopicKind kind);

}  // namespace truav::dds
