// Fuzz target: validation of every received DDS message type. The sample is built from the fuzz
// bytes as Cyclone would hand it over (scalars and bounded strings raw, sequences of any length
// with their buffers), then validated as a subscriber of run tag "fuzz" does. Checked beyond "no
// crash, no leak": a sample the validator accepts converts to the C++ message and back to a
// sample that is accepted again and converts to the same message.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include "common/dds/wire.h"
#include "fuzz_input.h"

namespace truav::dds {
namespace {

constexpr std::string_view kTag = "fuzz";

void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_dds_messages: invariant broken: %s\n", what);
    std::abort();
  }
}

// Most inputs get a valid header, so that the fuzzer spends its time past it.
template <class C>
void MaybeFixHeader(fuzz::FuzzInput& in, C* c) {
  const uint8_t mode = in.Take<uint8_t>();
  if (mode & 1) {
    c->schema_version = kSchemaVersion;
    c->obs_dim = kObsDim;
    c->act_dim = kActDim;
  }
  if (mode & 2) {
    std::memset(c->run_tag, 0, sizeof c->run_tag);
    std::memcpy(c->run_tag, kTag.data(), kTag.size());
  }
}

// A sequence's buffer: `hint` elements when the fuzzer asks for consistency, any length else.
template <class T, class Seq>
void FillSeq(fuzz::FuzzInput& in, uint32_t hint, std::vector<T>* storage, Seq* s) {
  const uint8_t how = in.Take<uint8_t>();
  const uint32_t n = (how & 3) != 0 ? hint : in.Length(1u << 16);
  storage->resize(n);
  for (T& v : *storage) {
    if constexpr (std::is_same_v<T, double>) {
      v = (how & 4) ? in.Take<double>() : 0.5;
    } else {
      v = (how & 8) ? in.Take<T>() : T{};
    }
  }
  s->_length = s->_maximum = n;
  s->_buffer = storage->empty() ? nullptr : storage->data();
  s->_release = false;
}

bool SameSegment(const Segment& a, const Segment& b) {
  return a.actor_id == b.actor_id && a.env_instance == b.env_instance &&
         a.policy_version == b.policy_version && a.seq == b.seq && a.num_steps == b.num_steps &&
         a.obs == b.obs && a.actions == b.actions && a.log_probs == b.log_probs &&
         a.rewards == b.rewards && a.step_flags == b.step_flags && a.final_obs == b.final_obs &&
         a.next_obs == b.next_obs && a.episode_returns == b.episode_returns &&
         a.episode_lengths == b.episode_lengths && a.episode_success == b.episode_success &&
         (a.timestamp_ns == 0 || a.timestamp_ns == b.timestamp_ns) &&  // 0: stamped on sending
         a.incarnation == b.incarnation;
}

void FuzzSegment(fuzz::FuzzInput& in) {
  truav_msg_Segment c;
  in.Bytes(&c, sizeof c);  // scalars and the run tag raw; the sequences are set below
  MaybeFixHeader(in, &c);
  const uint32_t T = c.num_steps % 64;
  if (in.Take<uint8_t>() & 1) c.num_steps = T;
  std::vector<double> obs, actions, log_probs, rewards, final_obs, next_obs, returns;
  std::vector<uint8_t> flags, success;
  std::vector<uint32_t> lengths;
  FillSeq(in, T * kObsDim, &obs, &c.obs);
  FillSeq(in, T * kActDim, &actions, &c.actions);
  FillSeq(in, T, &log_probs, &c.log_probs);
  FillSeq(in, T, &rewards, &c.rewards);
  FillSeq(in, T, &flags, &c.step_flags);
  uint32_t truncated = 0, ended = 0;
  for (uint8_t f : flags) {
    truncated += (f == kStepTruncated);
    ended += (f != 0);
  }
  FillSeq(in, truncated * kObsDim, &final_obs, &c.final_obs);
  FillSeq(in, kObsDim, &next_obs, &c.next_obs);
  FillSeq(in, ended, &returns, &c.episode_returns);
  FillSeq(in, ended, &lengths, &c.episode_lengths);
  FillSeq(in, ended, &success, &c.episode_success);
  if (Wire<Segment>::Validate(c, kTag)) return;
  Segment m, back;
  Wire<Segment>::FromWire(c, &m);
  truav_msg_Segment again;
  Wire<Segment>::ToWire(m, kTag, 1, &again);
  Require(!Wire<Segment>::Validate(again, kTag), "an accepted segment, sent on, is refused");
  Wire<Segment>::FromWire(again, &back);
  Require(SameSegment(m, back), "an accepted segment changes on its way round");
}

void FuzzWeights(fuzz::FuzzInput& in) {
  truav_msg_PolicyWeights c;
  in.Bytes(&c, sizeof c);
  MaybeFixHeader(in, &c);
  std::vector<uint8_t> policy;
  FillSeq(in, in.Length(4096), &policy, &c.policy);
  if (in.Take<uint8_t>() & 1) {
    c.checksum =
        Checksum64(std::string_view(reinterpret_cast<const char*>(policy.data()), policy.size()));
  }
  if (Wire<PolicyWeights>::Validate(c, kTag)) return;
  PolicyWeights m, back;
  Wire<PolicyWeights>::FromWire(c, &m);
  truav_msg_PolicyWeights again;
  Wire<PolicyWeights>::ToWire(m, kTag, 1, &again);
  Require(!Wire<PolicyWeights>::Validate(again, kTag), "accepted weights, sent on, are refused");
  Wire<PolicyWeights>::FromWire(again, &back);
  Require(m.version == back.version && m.iteration == back.iteration && m.policy == back.policy &&
              m.checksum == back.checksum && m.learner_session == back.learner_session,
          "accepted weights change on their way round");
}

// ActorStatus and LearnerMetrics hold scalars and bounded strings only: raw bytes fill them.
template <class Msg>
void FuzzFlat(fuzz::FuzzInput& in) {
  using C = typename Wire<Msg>::C;
  C c;
  in.Bytes(&c, sizeof c);
  MaybeFixHeader(in, &c);
  if (Wire<Msg>::Validate(c, kTag)) return;
  Msg m;
  Wire<Msg>::FromWire(c, &m);
  C again;
  Wire<Msg>::ToWire(m, kTag, 1, &again);
  Require(!Wire<Msg>::Validate(again, kTag), "an accepted sample, sent on, is refused");
}

}  // namespace
}  // namespace truav::dds

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  truav::fuzz::FuzzInput in(data, size);
  switch (in.Take<uint8_t>() % 4) {
    case 0:
      truav::dds::FuzzSegment(in);
      break;
    case 1:
      truav::dds::FuzzWeights(in);
      break;
    case 2:
      truav::dds::FuzzFlat<truav::dds::ActorStatus>(in);
      break;
    default:
      truav::dds::FuzzFlat<truav::dds::LearnerMetrics>(in);
      break;
  }
  return 0;
}
