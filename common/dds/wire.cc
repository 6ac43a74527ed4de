#include "common/dds/wire.h"

#include <cmath>
#include <cstring>

#include "common/sim/batch_env.h"

namespace truav::dds {

static_assert(truav_msg_OBS_DIM == sim::kObsDim, "idl/truav_msgs.idl OBS_DIM != sim::kObsDim");
static_assert(truav_msg_ACT_DIM == sim::kActDim, "idl/truav_msgs.idl ACT_DIM != sim::kActDim");
static_assert(truav_msg_SCHEMA_VERSION == kSchemaVersion, "schema version mismatch");
static_assert(truav_msg_RUN_TAG_MAX == kMaxRunTagLength, "run tag length mismatch");
static_assert(truav_msg_HOST_MAX == kMaxHostLength, "host length mismatch");
static_assert(truav_msg_STEP_TERMINATED == kStepTerminated &&
              truav_msg_STEP_TRUNCATED == kStepTruncated);
static_assert(sizeof(truav_msg_Segment::run_tag) == kMaxRunTagLength + 1);
static_assert(sizeof(truav_msg_ActorStatus::host) == kMaxHostLength + 1);
static_assert(sizeof(truav_msg_LearnerMetrics::wait_reason) == kMaxWaitReasonLength + 1);
static_assert(truav_msg_MAX_SEQ_STEP == kMaxSeqStep,
              "idl/truav_msgs.idl MAX_SEQ_STEP != kMaxSeqStep");

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kSchemaVersion:
      return "schema_version";
    case RejectReason::kSizes:
      return "sizes";
    case RejectReason::kNonFinite:
      return "non_finite";
    case RejectReason::kRunTag:
      return "run_tag";
    case RejectReason::kChecksum:
      return "checksum";
    case RejectReason::kInvalidValue:
      return "invalid_value";
    case RejectReason::kPayload:
      return "payload";
  }
  return "unknown";  // only for an integer cast to RejectReason: every enumerator is named above
}

namespace {

template <size_t N>
void CopyString(std::string_view s, char (&dst)[N]) {
  const size_t n = std::min(s.size(), N - 1);
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

// A bounded C string that may, from a hostile writer, lack its terminator.
template <size_t N>
std::optional<std::string_view> ReadString(const char (&src)[N]) {
  const void* end = std::memchr(src, '\0', N);
  if (end == nullptr) return std::nullopt;
  return std::string_view(src, static_cast<const char*>(end) - src);
}

template <class Seq, class T>
Seq Borrow(const std::vector<T>& v) {
  Seq s{};
  s._maximum = s._length = static_cast<uint32_t>(v.size());
  s._buffer = const_cast<T*>(v.data());
  s._release = false;
  return s;
}

template <class T, class Seq>
void CopySeq(const Seq& s, std::vector<T>* v) {
  v->assign(s._buffer, s._buffer + s._length);
}

template <class Seq>
bool SeqOk(const Seq& s) {
  return s._length == 0 || s._buffer != nullptr;
}

std::optional<Rejection> Reject(RejectReason r, std::string detail) {
  return Rejection{r, std::move(detail)};
}

// The checks common to every type: schema version, sizes, run tag.
template <class C>
std::optional<Rejection> CheckHeader(const C& c, std::string_view run_tag) {
  if (c.schema_version != kSchemaVersion)
    return Reject(RejectReason::kSchemaVersion, "schema_version " +
                                                    std::to_string(c.schema_version) +
                                                    ", expected " + std::to_string(kSchemaVersion));
  if (c.obs_dim != static_cast<uint32_t>(kObsDim) || c.act_dim != static_cast<uint32_t>(kActDim))
    return Reject(RejectReason::kSizes,
                  "obs_dim/act_dim " + std::to_string(c.obs_dim) + "/" + std::to_string(c.act_dim) +
                      ", expected " + std::to_string(kObsDim) + "/" + std::to_string(kActDim));
  auto tag = ReadString(c.run_tag);
  if (!tag) return Reject(RejectReason::kRunTag, "run_tag not terminated");
  if (*tag != run_tag)
    return Reject(RejectReason::kRunTag,
                  "run_tag '" + std::string(*tag) + "', expected '" + std::string(run_tag) + "'");
  return std::nullopt;
}

std::optional<Rejection> CheckLength(const char* field, uint32_t got, uint64_t want) {
  if (got != want)
    return Reject(RejectReason::kSizes, std::string(field) + " has " + std::to_string(got) +
                                            " values, expected " + std::to_string(want));
  return std::nullopt;
}

// The index of the first value of x[0, n) that is not finite (NaN or an infinity), or n. A
// segment's ~17,000 values are checked twice per message (writer and reader), so the common case
// is a branch-free test per block of kBlock values, which the compiler vectorises; only a block
// that holds a bad value is searched value by value. A value is not finite when its exponent bits
// are all set.
size_t FirstNonFinite(const double* x, size_t n) {
  constexpr size_t kBlock = 64;
  constexpr uint64_t kExponent = 0x7ff0000000000000ull;
  size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    uint64_t bad = 0;
    for (size_t j = 0; j < kBlock; ++j) {
      uint64_t bits;
      std::memcpy(&bits, x + i + j, sizeof bits);
      bad |= static_cast<uint64_t>((bits & kExponent) == kExponent);
    }
    if (bad != 0) break;
  }
  for (; i < n; ++i)
    if (!std::isfinite(x[i])) return i;
  return n;
}

std::optional<Rejection> CheckFinite(const char* field, const dds_sequence_double& s) {
  const size_t i = FirstNonFinite(s._buffer, s._length);
  if (i < s._length)
    return Reject(RejectReason::kNonFinite,
                  std::string(field) + "[" + std::to_string(i) + "] is not finite");
  return std::nullopt;
}

std::optional<Rejection> CheckFinite(const char* field, double v) {
  if (!std::isfinite(v))
    return Reject(RejectReason::kNonFinite, std::string(field) + " is not finite");
  return std::nullopt;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Segment

void Wire<Segment>::ToWire(const Segment& m, std::string_view run_tag, int64_t now_ns, C* c) {
  *c = C{};
  c->schema_version = kSchemaVersion;
  c->obs_dim = kObsDim;
  c->act_dim = kActDim;
  CopyString(run_tag, c->run_tag);
  c->actor_id = m.actor_id;
  c->env_instance = m.env_instance;
  c->policy_version = m.policy_version;
  c->seq = m.seq;
  c->num_steps = m.num_steps;
  c->obs = Borrow<dds_sequence_double>(m.obs);
  c->actions = Borrow<dds_sequence_double>(m.actions);
  c->log_probs = Borrow<dds_sequence_double>(m.log_probs);
  c->rewards = Borrow<dds_sequence_double>(m.rewards);
  c->step_flags = Borrow<dds_sequence_octet>(m.step_flags);
  c->final_obs = Borrow<dds_sequence_double>(m.final_obs);
  c->next_obs = Borrow<dds_sequence_double>(m.next_obs);
  c->episode_returns = Borrow<dds_sequence_double>(m.episode_returns);
  c->episode_lengths = Borrow<dds_sequence_unsigned_long>(m.episode_lengths);
  c->episode_success = Borrow<dds_sequence_octet>(m.episode_success);
  c->timestamp_ns = m.timestamp_ns != 0 ? m.timestamp_ns : now_ns;
  c->incarnation = m.incarnation;
}

std::optional<Rejection> Wire<Segment>::Validate(const C& c, std::string_view run_tag) {
  if (auto r = CheckHeader(c, run_tag)) return r;
  if (!SeqOk(c.obs) || !SeqOk(c.actions) || !SeqOk(c.log_probs) || !SeqOk(c.rewards) ||
      !SeqOk(c.step_flags) || !SeqOk(c.final_obs) || !SeqOk(c.next_obs) ||
      !SeqOk(c.episode_returns) || !SeqOk(c.episode_lengths) || !SeqOk(c.episode_success))
    return Reject(RejectReason::kSizes, "sequence without buffer");
  if (c.incarnation == 0) return Reject(RejectReason::kInvalidValue, "incarnation 0");
  const uint64_t T = c.num_steps;
  if (T < 1 || T > kMaxSegmentSteps)
    return Reject(RejectReason::kSizes, "num_steps " + std::to_string(T) + " outside [1, " +
                                            std::to_string(kMaxSegmentSteps) + "]");
  if (auto r = CheckLength("obs", c.obs._length, T * kObsDim)) return r;
  if (auto r = CheckLength("actions", c.actions._length, T * kActDim)) return r;
  if (auto r = CheckLength("log_probs", c.log_probs._length, T)) return r;
  if (auto r = CheckLength("rewards", c.rewards._length, T)) return r;
  if (auto r = CheckLength("step_flags", c.step_flags._length, T)) return r;
  if (auto r = CheckLength("next_obs", c.next_obs._length, kObsDim)) return r;
  uint64_t truncated = 0, ended = 0;
  for (uint32_t t = 0; t < T; ++t) {
    const uint8_t f = c.step_flags._buffer[t];
    if (f != 0 && f != kStepTerminated && f != kStepTruncated)
      return Reject(RejectReason::kInvalidValue,
                    "step_flags[" + std::to_string(t) + "] = " + std::to_string(f));
    truncated += (f == kStepTruncated);
    ended += (f != 0);
  }
  if (auto r = CheckLength("final_obs", c.final_obs._length, truncated * kObsDim)) return r;
  if (auto r = CheckLength("episode_returns", c.episode_returns._length, ended)) return r;
  if (auto r = CheckLength("episode_lengths", c.episode_lengths._length, ended)) return r;
  if (auto r = CheckLength("episode_success", c.episode_success._length, ended)) return r;
  for (uint32_t i = 0; i < ended; ++i) {
    if (c.episode_success._buffer[i] > 1)
      return Reject(RejectReason::kInvalidValue, "episode_success[" + std::to_string(i) + "] = " +
                                                     std::to_string(c.episode_success._buffer[i]));
    if (c.episode_lengths._buffer[i] == 0)
      return Reject(RejectReason::kInvalidValue, "episode_lengths[" + std::to_string(i) + "] = 0");
  }
  if (auto r = CheckFinite("obs", c.obs)) return r;
  if (auto r = CheckFinite("actions", c.actions)) return r;
  if (auto r = CheckFinite("log_probs", c.log_probs)) return r;
  if (auto r = CheckFinite("rewards", c.rewards)) return r;
  if (auto r = CheckFinite("final_obs", c.final_obs)) return r;
  if (auto r = CheckFinite("next_obs", c.next_obs)) return r;
  if (auto r = CheckFinite("episode_returns", c.episode_returns)) return r;
  return std::nullopt;
}

void Wire<Segment>::FromWire(const C& c, Segment* m) {
  m->actor_id = c.actor_id;
  m->env_instance = c.env_instance;
  m->policy_version = c.policy_version;
  m->seq = c.seq;
  m->num_steps = c.num_steps;
  CopySeq(c.obs, &m->obs);
  CopySeq(c.actions, &m->actions);
  CopySeq(c.log_probs, &m->log_probs);
  CopySeq(c.rewards, &m->rewards);
  CopySeq(c.step_flags, &m->step_flags);
  CopySeq(c.final_obs, &m->final_obs);
  CopySeq(c.next_obs, &m->next_obs);
  CopySeq(c.episode_returns, &m->episode_returns);
  CopySeq(c.episode_lengths, &m->episode_lengths);
  CopySeq(c.episode_success, &m->episode_success);
  m->timestamp_ns = c.timestamp_ns;
  m->incarnation = c.incarnation;
}

// ---------------------------------------------------------------------------------------------
// PolicyWeights

void Wire<PolicyWeights>::ToWire(const PolicyWeights& m, std::string_view run_tag, int64_t now_ns,
                                 C* c) {
  *c = C{};
  c->schema_version = kSchemaVersion;
  c->obs_dim = kObsDim;
  c->act_dim = kActDim;
  CopyString(run_tag, c->run_tag);
  c->version = m.version;
  c->iteration = m.iteration;
  c->policy._maximum = c->policy._length = static_cast<uint32_t>(m.policy.size());
  c->policy._buffer = reinterpret_cast<uint8_t*>(const_cast<char*>(m.policy.data()));
  c->policy._release = false;
  c->checksum = m.checksum != 0 ? m.checksum : Checksum64(m.policy);
  c->timestamp_ns = m.timestamp_ns != 0 ? m.timestamp_ns : now_ns;
  c->learner_session = m.learner_session;
}

std::optional<Rejection> Wire<PolicyWeights>::Validate(const C& c, std::string_view run_tag) {
  if (auto r = CheckHeader(c, run_tag)) return r;
  if (!SeqOk(c.policy)) return Reject(RejectReason::kSizes, "sequence without buffer");
  if (c.learner_session == 0) return Reject(RejectReason::kInvalidValue, "learner_session 0");
  if (c.policy._length == 0 || c.policy._length > kMaxPolicyBytes)
    return Reject(RejectReason::kSizes, "policy of " + std::to_string(c.policy._length) +
                                            " bytes outside [1, " +
                                            std::to_string(kMaxPolicyBytes) + "]");
  const uint64_t sum = Checksum64(
      std::string_view(reinterpret_cast<const char*>(c.policy._buffer), c.policy._length));
  if (sum != c.checksum)
    return Reject(RejectReason::kChecksum, "checksum " + std::to_string(c.checksum) +
                                               ", policy bytes give " + std::to_string(sum));
  return std::nullopt;
}

void Wire<PolicyWeights>::FromWire(const C& c, PolicyWeights* m) {
  m->version = c.version;
  m->iteration = c.iteration;
  m->policy.assign(reinterpret_cast<const char*>(c.policy._buffer), c.policy._length);
  m->checksum = c.checksum;
  m->timestamp_ns = c.timestamp_ns;
  m->learner_session = c.learner_session;
}

// ---------------------------------------------------------------------------------------------
// ActorStatus

// clang-format off (one field per line; clang-format does not settle on a layout of these)
#define TRUAV_STATUS_DOUBLES(X) \
  X(env_steps_per_s)            \
  X(return_mean)                \
  X(return_std)                 \
  X(return_min)                 \
  X(return_max)                 \
  X(episode_length_mean)
#define TRUAV_STATUS_OTHERS(X) \
  X(actor_id)                  \
  X(pid)                       \
  X(num_envs)                  \
  X(env_steps)                 \
  X(episodes)                  \
  X(segments_sent)             \
  X(policy_version)            \
  X(return_count)              \
  X(messages_rejected)         \
  X(weights_invalid)           \
  X(weights_undecodable)       \
  X(weights_not_newer)         \
  X(segments_failed)
// clang-format on

void Wire<ActorStatus>::ToWire(const ActorStatus& m, std::string_view run_tag, int64_t now_ns,
                               C* c) {
  *c = C{};
  c->schema_version = kSchemaVersion;
  c->obs_dim = kObsDim;
  c->act_dim = kActDim;
  CopyString(run_tag, c->run_tag);
  CopyString(m.host, c->host);
#define X(f) c->f = m.f;
  TRUAV_STATUS_DOUBLES(X)
  TRUAV_STATUS_OTHERS(X)
#undef X
  c->success_rate = m.survival_rate;  // the wire keeps the old name
  c->timestamp_ns = m.timestamp_ns != 0 ? m.timestamp_ns : now_ns;
}

std::optional<Rejection> Wire<ActorStatus>::Validate(const C& c, std::string_view run_tag) {
  if (auto r = CheckHeader(c, run_tag)) return r;
  if (!ReadString(c.host)) return Reject(RejectReason::kSizes, "host not terminated");
#define X(f) \
  if (auto r = CheckFinite(#f, c.f)) return r;
  TRUAV_STATUS_DOUBLES(X)
#undef X
  if (auto r = CheckFinite("success_rate", c.success_rate)) return r;
  if (c.env_steps_per_s < 0) return Reject(RejectReason::kInvalidValue, "env_steps_per_s < 0");
  if (c.success_rate < 0 || c.success_rate > 1)
    return Reject(RejectReason::kInvalidValue, "success_rate outside [0, 1]");
  return std::nullopt;
}

void Wire<ActorStatus>::FromWire(const C& c, ActorStatus* m) {
  m->host = std::string(*ReadString(c.host));
#define X(f) m->f = c.f;
  TRUAV_STATUS_DOUBLES(X)
  TRUAV_STATUS_OTHERS(X)
#undef X
  m->survival_rate = c.success_rate;
  m->timestamp_ns = c.timestamp_ns;
}

// ---------------------------------------------------------------------------------------------
// LearnerMetrics

// clang-format off (one field per line)
#define TRUAV_METRICS_DOUBLES(X) \
  X(return_mean)                 \
  X(return_std)                  \
  X(return_min)                  \
  X(return_max)                  \
  X(episode_length_mean)         \
  X(policy_loss)                 \
  X(value_loss)                  \
  X(entropy)                     \
  X(approx_kl)                   \
  X(clip_fraction)               \
  X(explained_variance)          \
  X(learning_rate)               \
  X(env_steps_per_s)             \
  X(time_wait_s)                 \
  X(time_update_s)               \
  X(time_dds_s)                  \
  X(wall_time_s)                 \
  X(wait_s)
#define TRUAV_METRICS_OTHERS(X) \
  X(iteration)                  \
  X(env_steps)                  \
  X(policy_version)             \
  X(episodes)                   \
  X(actors_alive)               \
  X(segments_used)              \
  X(segments_dropped)           \
  X(segments_invalid)           \
  X(segments_stale)             \
  X(segments_ahead)             \
  X(segments_duplicate)         \
  X(segments_seq_jump)          \
  X(segments_wrong_shape)       \
  X(segments_logprob_mismatch)  \
  X(status_invalid)
// clang-format on

void Wire<LearnerMetrics>::ToWire(const LearnerMetrics& m, std::string_view run_tag, int64_t now_ns,
                                  C* c) {
  *c = C{};
  c->schema_version = kSchemaVersion;
  c->obs_dim = kObsDim;
  c->act_dim = kActDim;
  CopyString(run_tag, c->run_tag);
  CopyString(m.wait_reason, c->wait_reason);
#define X(f) c->f = m.f;
  TRUAV_METRICS_DOUBLES(X)
  TRUAV_METRICS_OTHERS(X)
#undef X
  c->success_rate = m.survival_rate;  // the wire keeps the old name
  c->timestamp_ns = m.timestamp_ns != 0 ? m.timestamp_ns : now_ns;
}

std::optional<Rejection> Wire<LearnerMetrics>::Validate(const C& c, std::string_view run_tag) {
  if (auto r = CheckHeader(c, run_tag)) return r;
#define X(f) \
  if (auto r = CheckFinite(#f, c.f)) return r;
  TRUAV_METRICS_DOUBLES(X)
#undef X
  if (auto r = CheckFinite("success_rate", c.success_rate)) return r;
  if (!ReadString(c.wait_reason)) return Reject(RejectReason::kSizes, "wait_reason not terminated");
  if (c.wait_s < 0) return Reject(RejectReason::kInvalidValue, "wait_s < 0");
  return std::nullopt;
}

void Wire<LearnerMetrics>::FromWire(const C& c, LearnerMetrics* m) {
  m->wait_reason = std::string(*ReadString(c.wait_reason));
#define X(f) m->f = c.f;
  TRUAV_METRICS_DOUBLES(X)
  TRUAV_METRICS_OTHERS(X)
#undef X
  m->survival_rate = c.success_rate;
  m->timestamp_ns = c.timestamp_ns;
}

// ---------------------------------------------------------------------------------------------

uint64_t Checksum64(std::string_view bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char b : bytes) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h;
}

Status CheckRunTag(std::string_view run_tag) {
  if (run_tag.empty() || run_tag.size() > kMaxRunTagLength)
    return Status::InvalidArgument("run tag '{}' must have 1 to {} characters", run_tag,
                                   kMaxRunTagLength);
  for (char ch : run_tag) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_';
    if (!ok)
      return Status::InvalidArgument("run tag '{}' may only contain letters, digits and '_'",
                                     run_tag);
  }
  return Status::Ok();
}

const char* TopicKindName(TopicKind kind) {
  switch (kind) {
    case TopicKind::kSegments:
      return "segments";
    case TopicKind::kWeights:
      return "weights";
    case TopicKind::kActorStatus:
      return "actor_status";
    case TopicKind::kLearnerMetrics:
      return "learner_metrics";
  }
  return "unknown";  // only for an integer cast to TopicKind: every enumerator is named above
}

std::string TopicName(std::string_view run_tag, TopicKind kind) {
  return "truav/" + std::string(run_tag) + "/" + TopicKindName(kind);
}

}  // namespace truav::dds
