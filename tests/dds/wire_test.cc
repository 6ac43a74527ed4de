// The validator and conversions of common/dds/wire.h, without DDS traffic.
#include "common/dds/wire.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <thread>

#include "test_util.h"

namespace truav::dds {
namespace {

using testing::MakeSegment;
using testing::MakeWeights;

constexpr char kTag[] = "wire_run";

TEST(WireTest, SizesMatchSimulator) {
  EXPECT_EQ(truav_msg_OBS_DIM, sim::kObsDim);
  EXPECT_EQ(truav_msg_ACT_DIM, sim::kActDim);
}

TEST(WireTest, SegmentRoundTripAndValid) {
  const Segment in = MakeSegment(200, 5);
  Wire<Segment>::C c;
  Wire<Segment>::ToWire(in, kTag, 1, &c);
  EXPECT_EQ(c.schema_version, kSchemaVersion);
  EXPECT_EQ(c.obs_dim, 12u);
  EXPECT_STREQ(c.run_tag, kTag);
  EXPECT_FALSE(Wire<Segment>::Validate(c, kTag).has_value());
  Segment out;
  Wire<Segment>::FromWire(c, &out);
  EXPECT_EQ(out.obs, in.obs);
  EXPECT_EQ(out.step_flags, in.step_flags);
  EXPECT_EQ(out.final_obs, in.final_obs);
  EXPECT_EQ(out.episode_lengths, in.episode_lengths);
}

RejectReason SegmentReason(const Segment& s, const char* tag = kTag,
                           void (*tweak)(truav_msg_Segment*) = nullptr) {
  Wire<Segment>::C c;
  Wire<Segment>::ToWire(s, kTag, 1, &c);
  if (tweak) tweak(&c);
  auto r = Wire<Segment>::Validate(c, tag);
  EXPECT_TRUE(r.has_value());
  return r ? r->reason : RejectReason::kInvalidValue;
}

TEST(WireTest, SegmentRejections) {
  const Segment good = MakeSegment(20, 0);
  EXPECT_EQ(SegmentReason(good, "other_run"), RejectReason::kRunTag);
  EXPECT_EQ(SegmentReason(good, kTag, [](truav_msg_Segment* c) { c->schema_version = 2; }),
            RejectReason::kSchemaVersion);
  EXPECT_EQ(SegmentReason(good, kTag, [](truav_msg_Segment* c) { c->obs_dim = 13; }),
            RejectReason::kSizes);
  EXPECT_EQ(SegmentReason(good, kTag, [](truav_msg_Segment* c) { c->num_steps = 0; }),
            RejectReason::kSizes);
  EXPECT_EQ(SegmentReason(good, kTag, [](truav_msg_Segment* c) { c->num_steps = 1u << 30; }),
            RejectReason::kSizes);
  Segment s = good;
  s.obs.pop_back();
  EXPECT_EQ(SegmentReason(s), RejectReason::kSizes);
  s = good;
  s.final_obs.clear();  // truncated step without its bootstrap observation
  EXPECT_EQ(SegmentReason(s), RejectReason::kSizes);
  s = good;
  s.episode_returns.pop_back();
  EXPECT_EQ(SegmentReason(s), RejectReason::kSizes);
  s = good;
  s.rewards[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(SegmentReason(s), RejectReason::kNonFinite);
  s = good;
  s.next_obs[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(SegmentReason(s), RejectReason::kNonFinite);
  s = good;
  s.step_flags[5] = 3;
  EXPECT_EQ(SegmentReason(s), RejectReason::kInvalidValue);
  s = good;
  s.episode_success[0] = 2;
  EXPECT_EQ(SegmentReason(s), RejectReason::kInvalidValue);
  // An unterminated run tag from a hostile writer.
  EXPECT_EQ(SegmentReason(good, kTag,
                          [](truav_msg_Segment* c) { memset(c->run_tag, 'a', sizeof c->run_tag); }),
            RejectReason::kRunTag);
}

TEST(WireTest, WeightsChecksum) {
  PolicyWeights w = MakeWeights(3, 1000);
  Wire<PolicyWeights>::C c;
  Wire<PolicyWeights>::ToWire(w, kTag, 1, &c);
  EXPECT_EQ(c.checksum, Checksum64(w.policy));
  EXPECT_FALSE(Wire<PolicyWeights>::Validate(c, kTag).has_value());
  c.policy._buffer[10] ^= 1;
  auto r = Wire<PolicyWeights>::Validate(c, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kChecksum);
  c.policy._buffer[10] ^= 1;
  c.policy._length = 0;
  r = Wire<PolicyWeights>::Validate(c, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kSizes);
}

// A non-finite value anywhere in a long sequence (inside a checked block, at a block's edges, in
// the tail after the last whole block) is found, and the first one is the one named.
TEST(WireTest, FirstNonFiniteValueOfASegmentIsNamedWherever) {
  const Segment good = MakeSegment(200, 5);
  const size_t n = good.obs.size();
  ASSERT_GT(n, 1000u);
  for (size_t i : {size_t{0}, size_t{1}, size_t{63}, size_t{64}, size_t{65}, size_t{127},
                   size_t{128}, n / 2, n - 65, n - 64, n - 2, n - 1}) {
    for (double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()}) {
      Segment s = good;
      s.obs[i] = bad;
      if (i + 3 < n) s.obs[i + 3] = bad;  // a second one later: the first is named
      Wire<Segment>::C c;
      Wire<Segment>::ToWire(s, kTag, 1, &c);
      const auto r = Wire<Segment>::Validate(c, kTag);
      ASSERT_TRUE(r.has_value()) << i;
      EXPECT_EQ(r->reason, RejectReason::kNonFinite) << i;
      EXPECT_EQ(r->detail, "obs[" + std::to_string(i) + "] is not finite") << i;
    }
  }
  // The largest finite values and subnormals are finite.
  Segment s = good;
  s.obs[70] = std::numeric_limits<double>::max();
  s.obs[71] = -std::numeric_limits<double>::max();
  s.obs[72] = std::numeric_limits<double>::denorm_min();
  Wire<Segment>::C c;
  Wire<Segment>::ToWire(s, kTag, 1, &c);
  EXPECT_FALSE(Wire<Segment>::Validate(c, kTag).has_value());
}

TEST(WireTest, StatusAndMetricsNonFinite) {
  ActorStatus st;
  st.host = "h";
  st.return_mean = std::nan("");
  Wire<ActorStatus>::C c;
  Wire<ActorStatus>::ToWire(st, kTag, 1, &c);
  auto r = Wire<ActorStatus>::Validate(c, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kNonFinite);
  LearnerMetrics m;
  m.approx_kl = -std::numeric_limits<double>::infinity();
  Wire<LearnerMetrics>::C cm;
  Wire<LearnerMetrics>::ToWire(m, kTag, 1, &cm);
  r = Wire<LearnerMetrics>::Validate(cm, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, RejectReason::kNonFinite);
  // The wait fields: finite, not negative, a terminated reason.
  m.approx_kl = 0;
  m.wait_s = -1;
  Wire<LearnerMetrics>::ToWire(m, kTag, 1, &cm);
  r = Wire<LearnerMetrics>::Validate(cm, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->detail, "wait_s < 0");
  m.wait_s = 2;
  m.wait_reason = std::string(300, 'w');  // cut to WAIT_REASON_MAX on the way out
  Wire<LearnerMetrics>::ToWire(m, kTag, 1, &cm);
  EXPECT_FALSE(Wire<LearnerMetrics>::Validate(cm, kTag).has_value());
  LearnerMetrics back;
  Wire<LearnerMetrics>::FromWire(cm, &back);
  EXPECT_EQ(back.wait_reason, std::string(kMaxWaitReasonLength, 'w'));
  std::memset(cm.wait_reason, 'w', sizeof cm.wait_reason);
  r = Wire<LearnerMetrics>::Validate(cm, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->detail, "wait_reason not terminated");
}

TEST(WireTest, RunTagsAndTopicNames) {
  EXPECT_TRUE(CheckRunTag("run_01").ok());
  EXPECT_FALSE(CheckRunTag("").ok());
  EXPECT_FALSE(CheckRunTag("a/b").ok());
  EXPECT_FALSE(CheckRunTag("a-b").ok());
  EXPECT_FALSE(CheckRunTag(std::string(65, 'a')).ok());
  EXPECT_EQ(TopicName("r1", TopicKind::kWeights), "truav/r1/weights");
  EXPECT_EQ(TopicName("r1", TopicKind::kSegments), "truav/r1/segments");
}

TEST(WireTest, InMemoryChannelTimesOutAndDelivers) {
  InMemoryChannel<Segment> ch(4);
  std::vector<Segment> got;
  auto t0 = std::chrono::steady_clock::now();
  auto n = ch.Take(&got, 8, std::chrono::milliseconds(50));
  EXPECT_EQ(n.value(), 0u);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(45));
  ASSERT_TRUE(ch.Publish(MakeSegment(5, 1)).ok());
  n = ch.Take(&got, 8, std::chrono::seconds(1));
  EXPECT_EQ(n.value(), 1u);
  EXPECT_EQ(got[0].seq, 1u);
}

TEST(WireTest, StatusValuesOutsideTheirDomainAreRefused) {
  auto reason = [](std::function<void(ActorStatus&)> damage) -> std::string {
    ActorStatus st;
    st.host = "h";
    damage(st);
    Wire<ActorStatus>::C c;
    Wire<ActorStatus>::ToWire(st, kTag, 1, &c);
    auto r = Wire<ActorStatus>::Validate(c, kTag);
    return r ? std::string(RejectReasonName(r->reason)) + ": " + r->detail : "accepted";
  };
  EXPECT_EQ(reason([](ActorStatus&) {}), "accepted");
  EXPECT_EQ(reason([](ActorStatus& s) { s.env_steps_per_s = -1; }),
            "invalid_value: env_steps_per_s < 0");
  EXPECT_EQ(reason([](ActorStatus& s) { s.survival_rate = 1.01; }),
            "invalid_value: success_rate outside [0, 1]");
  EXPECT_EQ(reason([](ActorStatus& s) { s.survival_rate = -0.01; }),
            "invalid_value: success_rate outside [0, 1]");
  EXPECT_EQ(reason([](ActorStatus& s) { s.survival_rate = 1; }), "accepted");
  // A host name without its terminator (a hostile writer's bounded string).
  ActorStatus st;
  st.host = "h";
  Wire<ActorStatus>::C c;
  Wire<ActorStatus>::ToWire(st, kTag, 1, &c);
  std::memset(c.host, 'x', sizeof c.host);
  auto r = Wire<ActorStatus>::Validate(c, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->detail, "host not terminated");
}

// What Cyclone never hands over, but a validator must not trust: a length without a buffer; and
// an ended episode of length 0.
TEST(WireTest, SequenceWithoutBufferAndZeroLengthEpisodeAreRefused) {
  const Segment s = MakeSegment(5, 1);
  Wire<Segment>::C c;
  Wire<Segment>::ToWire(s, kTag, 1, &c);
  ASSERT_FALSE(Wire<Segment>::Validate(c, kTag).has_value());
  c.rewards._buffer = nullptr;
  auto r = Wire<Segment>::Validate(c, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->detail, "sequence without buffer");
  Segment z = MakeSegment(5, 1);
  ASSERT_FALSE(z.episode_lengths.empty());
  z.episode_lengths[0] = 0;
  Wire<Segment>::ToWire(z, kTag, 1, &c);
  r = Wire<Segment>::Validate(c, kTag);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->detail, "episode_lengths[0] = 0");
}

TEST(WireTest, EveryRejectReasonAndTopicHasItsName) {
  const std::set<std::string> reasons = {
      RejectReasonName(RejectReason::kSchemaVersion), RejectReasonName(RejectReason::kSizes),
      RejectReasonName(RejectReason::kNonFinite),     RejectReasonName(RejectReason::kRunTag),
      RejectReasonName(RejectReason::kChecksum),      RejectReasonName(RejectReason::kInvalidValue),
      RejectReasonName(RejectReason::kPayload)};
  EXPECT_EQ(reasons.size(), static_cast<size_t>(kNumRejectReasons));
  EXPECT_EQ(reasons.count("unknown"), 0u);
  EXPECT_EQ(TopicName("r", TopicKind::kActorStatus), "truav/r/actor_status");
  EXPECT_EQ(TopicName("r", TopicKind::kLearnerMetrics), "truav/r/learner_metrics");
}

// An interrupted Take returns at once with nothing, whether the interrupt comes before or while
// it waits; one that is not interrupted waits its whole timeout. The Take waits up to 120 s and
// must return within 30 s (far above any scheduling delay), so a Take the interrupt does not
// wake fails instead of passing late. The interrupt is used up: the next Take waits again.
TEST(WireTest, InMemoryChannelInterruptWakesATake) {
  using namespace std::chrono_literals;
  InMemoryChannel<Segment> ch(4);
  std::vector<Segment> got;
  for (const bool before : {true, false}) {
    if (before) ch.Interrupt();
    std::thread t([&] {
      if (!before) {
        std::this_thread::sleep_for(100ms);
        ch.Interrupt();
      }
    });
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(ch.Take(&got, 8, 120s).value(), 0u);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s)
        << (before ? "an earlier" : "a concurrent") << " interrupt did not wake the Take";
    t.join();
    EXPECT_TRUE(got.empty());
  }
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(ch.Take(&got, 8, 200ms).value(), 0u);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 190ms) << "the interrupt was not used up";
}

}  // namespace
}  // namespace truav::dds
