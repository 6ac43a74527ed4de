// Real DDS in one process (loopback-only configuration): typed round trips, QoS behaviour,
// rejection of malformed samples, isolation of runs and domains, timeouts.
// Each test uses its own domain id and a unique run tag.
#include "common/dds/pubsub.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <thread>

#include "common/dds/config.h"
#include "test_util.h"

namespace truav::dds {
namespace {

using namespace std::chrono_literals;
using testing::MakeParticipant;
using testing::MakeSegment;
using testing::MakeWeights;
using testing::Must;
using testing::UniqueTag;

// Takes until n messages arrived or timeout passed.
template <class Msg>
std::vector<Msg> TakeN(Subscriber<Msg>& sub, size_t n, Duration timeout = 5s) {
  std::vector<Msg> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    auto r =
        sub.Take(&out, n - out.size(),
                 std::chrono::duration_cast<Duration>(deadline - std::chrono::steady_clock::now()));
    EXPECT_TRUE(r.ok()) << r.message();
    if (!r.ok()) break;
  }
  return out;
}

TEST(DdsPubSubTest, SegmentRoundTripAllFields) {
  const std::string tag = UniqueTag("seg");
  auto pa = MakeParticipant(20, tag), pb = MakeParticipant(20, tag);
  ASSERT_TRUE(pa && pb);
  auto sub = Must(SegmentSubscriber::Create(pb));
  auto pub = Must(SegmentPublisher::Create(pa));
  ASSERT_TRUE(sub && pub);
  ASSERT_TRUE(pub->WaitForSubscribers(1, 5s).ok());
  std::vector<Segment> sent;
  for (uint64_t i = 0; i < 5; ++i) sent.push_back(MakeSegment(200, i, 7, 3));
  sent.push_back(MakeSegment(1, 5));  // T = 1, no episode end
  for (const auto& s : sent) ASSERT_TRUE(pub->Publish(s).ok());
  auto got = TakeN(*sub, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (size_t i = 0; i < got.size(); ++i) {
    const Segment &a = sent[i], &b = got[i];
    EXPECT_EQ(b.actor_id, a.actor_id);
    EXPECT_EQ(b.env_instance, a.env_instance);
    EXPECT_EQ(b.policy_version, a.policy_version);
    EXPECT_EQ(b.seq, a.seq);
    EXPECT_EQ(b.num_steps, a.num_steps);
    EXPECT_EQ(b.obs, a.obs);
    EXPECT_EQ(b.actions, a.actions);
    EXPECT_EQ(b.log_probs, a.log_probs);
    EXPECT_EQ(b.rewards, a.rewards);
    EXPECT_EQ(b.step_flags, a.step_flags);
    EXPECT_EQ(b.final_obs, a.final_obs);
    EXPECT_EQ(b.next_obs, a.next_obs);
    EXPECT_EQ(b.episode_returns, a.episode_returns);
    EXPECT_EQ(b.episode_lengths, a.episode_lengths);
    EXPECT_EQ(b.episode_success, a.episode_success);
    EXPECT_EQ(b.timestamp_ns, a.timestamp_ns);
  }
  EXPECT_EQ(sub->rejected_total(), 0u);
  EXPECT_EQ(sub->received(), sent.size());
  EXPECT_EQ(pub->stats().published, sent.size());
  EXPECT_EQ(sub->matched_publishers(), 1u);
}

TEST(DdsPubSubTest, WeightsRoundTripAndTimestamp) {
  const std::string tag = UniqueTag("w");
  auto p = MakeParticipant(21, tag);
  ASSERT_TRUE(p);
  auto sub = Must(WeightsSubscriber::Create(p));
  auto pub = Must(WeightsPublisher::Create(p));
  ASSERT_TRUE(sub && pub);
  PolicyWeights w = MakeWeights(9, 100000);
  ASSERT_TRUE(pub->Publish(w).ok());
  auto got = TakeN(*sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].version, 9u);
  EXPECT_EQ(got[0].iteration, 90u);
  EXPECT_EQ(got[0].policy, w.policy);
  EXPECT_EQ(got[0].checksum, Checksum64(w.policy));
  EXPECT_GT(got[0].timestamp_ns, 1'600'000'000'000'000'000);  // stamped by the publisher
}

TEST(DdsPubSubTest, StatusAndMetricsRoundTripLatestPerKeyForLateMonitor) {
  const std::string tag = UniqueTag("mon");
  auto p = MakeParticipant(22, tag);
  ASSERT_TRUE(p);
  auto spub = Must(ActorStatusPublisher::Create(p));
  auto mpub = Must(MetricsPublisher::Create(p));
  ASSERT_TRUE(spub && mpub);
  for (uint32_t actor : {1u, 2u})
    for (uint64_t k = 1; k <= 3; ++k) {
      ActorStatus s;
      s.actor_id = actor;
      s.host = "host-" + std::to_string(actor);
      s.pid = 1000 + actor;
      s.num_envs = 8;
      s.env_steps_per_s = 1234.5;
      s.env_steps = k * 100;
      s.episodes = k;
      s.segments_sent = k * 2;
      s.policy_version = k;
      s.return_count = 10;
      s.return_mean = 1.5;
      s.return_std = 0.5;
      s.return_min = 0.1;
      s.return_max = 3.25;
      s.episode_length_mean = 150;
      s.survival_rate = 0.75;
      s.messages_rejected = 4;
      s.timestamp_ns = 77;
      ASSERT_TRUE(spub->Publish(s).ok());
    }
  for (uint64_t it = 1; it <= 5; ++it) {
    LearnerMetrics m;
    m.iteration = it;
    m.env_steps = it * 4096;
    m.policy_version = it;
    m.episodes = 20;
    m.return_mean = 2.5;
    m.return_std = 1;
    m.return_min = -1;
    m.return_max = 4;
    m.episode_length_mean = 180;
    m.survival_rate = 0.5;
    m.policy_loss = -0.01;
    m.value_loss = 0.3;
    m.entropy = 5.6;
    m.approx_kl = 0.01;
    m.clip_fraction = 0.12;
    m.explained_variance = 0.8;
    m.learning_rate = 3e-4;
    m.env_steps_per_s = 20000;
    m.time_wait_s = 0.2;
    m.time_update_s = 0.5;
    m.time_dds_s = 0.01;
    m.wall_time_s = 3.5 * it;
    m.actors_alive = 1;
    m.segments_used = 21;
    m.segments_dropped = 2;
    m.wait_reason = "waiting for segments: " + std::to_string(it);
    m.wait_s = 0.25 * it;
    ASSERT_TRUE(mpub->Publish(m).ok());
  }
  // A monitor started afterwards gets the latest status of each actor and the latest metrics.
  auto monitor = MakeParticipant(22, tag);
  auto ssub = Must(ActorStatusSubscriber::Create(monitor));
  auto msub = Must(MetricsSubscriber::Create(monitor));
  ASSERT_TRUE(ssub && msub);
  auto statuses = TakeN(*ssub, 2, 3s);
  ASSERT_EQ(statuses.size(), 2u);
  std::vector<ActorStatus> more;
  EXPECT_EQ(ssub->Take(&more, 10, 200ms).value(), 0u);  // only the latest per actor
  for (const auto& s : statuses) {
    EXPECT_EQ(s.policy_version, 3u);
    EXPECT_EQ(s.host, "host-" + std::to_string(s.actor_id));
    EXPECT_EQ(s.pid, static_cast<int32_t>(1000 + s.actor_id));
    EXPECT_EQ(s.num_envs, 8u);
    EXPECT_EQ(s.env_steps_per_s, 1234.5);
    EXPECT_EQ(s.env_steps, 300u);
    EXPECT_EQ(s.episodes, 3u);
    EXPECT_EQ(s.segments_sent, 6u);
    EXPECT_EQ(s.return_count, 10u);
    EXPECT_EQ(s.return_mean, 1.5);
    EXPECT_EQ(s.return_std, 0.5);
    EXPECT_EQ(s.return_min, 0.1);
    EXPECT_EQ(s.return_max, 3.25);
    EXPECT_EQ(s.episode_length_mean, 150);
    EXPECT_EQ(s.survival_rate, 0.75);
    EXPECT_EQ(s.messages_rejected, 4u);
    EXPECT_EQ(s.timestamp_ns, 77);
  }
  auto metrics = TakeN(*msub, 1, 3s);
  ASSERT_EQ(metrics.size(), 1u);
  const LearnerMetrics& m = metrics[0];
  EXPECT_EQ(m.iteration, 5u);
  EXPECT_EQ(m.env_steps, 5u * 4096);
  EXPECT_EQ(m.policy_version, 5u);
  EXPECT_EQ(m.episodes, 20u);
  EXPECT_EQ(m.return_mean, 2.5);
  EXPECT_EQ(m.return_std, 1);
  EXPECT_EQ(m.return_min, -1);
  EXPECT_EQ(m.return_max, 4);
  EXPECT_EQ(m.episode_length_mean, 180);
  EXPECT_EQ(m.survival_rate, 0.5);
  EXPECT_EQ(m.policy_loss, -0.01);
  EXPECT_EQ(m.value_loss, 0.3);
  EXPECT_EQ(m.entropy, 5.6);
  EXPECT_EQ(m.approx_kl, 0.01);
  EXPECT_EQ(m.clip_fraction, 0.12);
  EXPECT_EQ(m.explained_variance, 0.8);
  EXPECT_EQ(m.learning_rate, 3e-4);
  EXPECT_EQ(m.env_steps_per_s, 20000);
  EXPECT_EQ(m.time_wait_s, 0.2);
  EXPECT_EQ(m.time_update_s, 0.5);
  EXPECT_EQ(m.time_dds_s, 0.01);
  EXPECT_EQ(m.wall_time_s, 17.5);
  EXPECT_EQ(m.actors_alive, 1u);
  EXPECT_EQ(m.segments_used, 21u);
  EXPECT_EQ(m.segments_dropped, 2u);
  EXPECT_EQ(m.wait_reason, "waiting for segments: 5");
  EXPECT_EQ(m.wait_s, 1.25);
}

TEST(DdsPubSubTest, LateJoiningReaderGetsCurrentWeightsAtOnce) {
  const std::string tag = UniqueTag("late");
  auto learner = MakeParticipant(23, tag);
  ASSERT_TRUE(learner);
  auto pub = Must(WeightsPublisher::Create(learner));
  ASSERT_TRUE(pub);
  for (uint64_t v = 1; v <= 3; ++v) ASSERT_TRUE(pub->Publish(MakeWeights(v)).ok());
  auto actor = MakeParticipant(23, tag);
  auto sub = Must(WeightsSubscriber::Create(actor));
  ASSERT_TRUE(sub);
  // Nothing is published after the subscriber exists: what arrives is the writer's history.
  std::vector<PolicyWeights> got;
  ASSERT_TRUE(sub->Take(&got, 10, 30s).ok());
  ASSERT_EQ(got.size(), 1u);  // keep-last 1: only the current policy
  EXPECT_EQ(got[0].version, 3u);
  EXPECT_EQ(got[0].policy, MakeWeights(3).policy);
}

// A raw (non-truav) writer on the subscriber's topic: everything it sends must be checked.
template <class C>
dds_entity_t RawWriter(Participant& p, TopicKind kind, const dds_topic_descriptor_t* desc) {
  const dds_entity_t topic =
      dds_create_topic(p.handle(), desc, p.topic_name(kind).c_str(), nullptr, nullptr);
  EXPECT_GT(topic, 0);
  dds_qos_t* q = MakeQos(kind, true, PublisherOptions{}, SubscriberOptions{});
  const dds_entity_t w = dds_create_writer(p.handle(), topic, q, nullptr);
  dds_delete_qos(q);
  EXPECT_GT(w, 0);
  return w;
}

TEST(DdsPubSubTest, MalformedSegmentsAreRejectedAndCounted) {
  const std::string tag = UniqueTag("bad");
  auto p = MakeParticipant(24, tag);
  ASSERT_TRUE(p);
  auto sub = Must(SegmentSubscriber::Create(p));
  ASSERT_TRUE(sub);
  const dds_entity_t w =
      RawWriter<truav_msg_Segment>(*p, TopicKind::kSegments, &truav_msg_Segment_desc);

  const Segment good = MakeSegment(20, 0);
  Segment nan = good;
  nan.rewards[4] = std::numeric_limits<float>::quiet_NaN();
  Segment short_obs = good;
  short_obs.obs.resize(good.obs.size() - 12);
  auto write = [&](const Segment& s, void (*tweak)(truav_msg_Segment*)) {
    truav_msg_Segment c;
    Wire<Segment>::ToWire(s, tag, 1, &c);
    if (tweak) tweak(&c);
    ASSERT_EQ(dds_write(w, &c), DDS_RETCODE_OK);
  };
  write(good, [](truav_msg_Segment* c) { c->schema_version = 99; });
  write(good, [](truav_msg_Segment* c) { c->act_dim = 3; });
  write(short_obs, nullptr);
  write(nan, nullptr);
  write(good, [](truav_msg_Segment* c) { std::strcpy(c->run_tag, "someone_else"); });
  Segment bad_flag = good;  // (tweaks must not touch arrays: the C sample borrows them)
  bad_flag.step_flags[0] = 7;
  write(bad_flag, nullptr);
  write(good, nullptr);  // the stream goes on after bad samples

  auto got = TakeN(*sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].obs, good.obs);
  EXPECT_EQ(sub->rejected(RejectReason::kSchemaVersion), 1u);
  EXPECT_EQ(sub->rejected(RejectReason::kSizes), 2u);
  EXPECT_EQ(sub->rejected(RejectReason::kNonFinite), 1u);
  EXPECT_EQ(sub->rejected(RejectReason::kRunTag), 1u);
  EXPECT_EQ(sub->rejected(RejectReason::kInvalidValue), 1u);
  EXPECT_EQ(sub->rejected_total(), 6u);
  EXPECT_EQ(sub->stats().rejected_total, 6u);
  EXPECT_EQ(sub->received(), 1u);
}

TEST(DdsPubSubTest, MalformedWeightsStatusMetricsAreRejected) {
  const std::string tag = UniqueTag("badw");
  auto p = MakeParticipant(25, tag);
  ASSERT_TRUE(p);
  auto wsub = Must(WeightsSubscriber::Create(p));
  auto ssub = Must(ActorStatusSubscriber::Create(p));
  auto msub = Must(MetricsSubscriber::Create(p));
  ASSERT_TRUE(wsub && ssub && msub);

  const dds_entity_t ww =
      RawWriter<truav_msg_PolicyWeights>(*p, TopicKind::kWeights, &truav_msg_PolicyWeights_desc);
  PolicyWeights w = MakeWeights(1, 5000);
  truav_msg_PolicyWeights cw;
  Wire<PolicyWeights>::ToWire(w, tag, 1, &cw);
  cw.checksum ^= 1;
  ASSERT_EQ(dds_write(ww, &cw), DDS_RETCODE_OK);
  std::vector<PolicyWeights> gw;
  EXPECT_EQ(wsub->Take(&gw, 1, 300ms).value(), 0u);
  EXPECT_EQ(wsub->rejected(RejectReason::kChecksum), 1u);
  cw.checksum ^= 1;
  cw.obs_dim = 11;
  ASSERT_EQ(dds_write(ww, &cw), DDS_RETCODE_OK);
  EXPECT_EQ(wsub->Take(&gw, 1, 300ms).value(), 0u);
  EXPECT_EQ(wsub->rejected(RejectReason::kSizes), 1u);

  const dds_entity_t sw =
      RawWriter<truav_msg_ActorStatus>(*p, TopicKind::kActorStatus, &truav_msg_ActorStatus_desc);
  ActorStatus st;
  st.actor_id = 1;
  st.return_mean = std::numeric_limits<double>::quiet_NaN();
  truav_msg_ActorStatus cs;
  Wire<ActorStatus>::ToWire(st, tag, 1, &cs);
  ASSERT_EQ(dds_write(sw, &cs), DDS_RETCODE_OK);
  std::vector<ActorStatus> gs;
  EXPECT_EQ(ssub->Take(&gs, 1, 300ms).value(), 0u);
  EXPECT_EQ(ssub->rejected(RejectReason::kNonFinite), 1u);

  const dds_entity_t mw = RawWriter<truav_msg_LearnerMetrics>(*p, TopicKind::kLearnerMetrics,
                                                              &truav_msg_LearnerMetrics_desc);
  LearnerMetrics m;
  truav_msg_LearnerMetrics cm;
  Wire<LearnerMetrics>::ToWire(m, tag, 1, &cm);
  cm.schema_version = 0;
  ASSERT_EQ(dds_write(mw, &cm), DDS_RETCODE_OK);
  std::vector<LearnerMetrics> gm;
  EXPECT_EQ(msub->Take(&gm, 1, 300ms).value(), 0u);
  EXPECT_EQ(msub->rejected(RejectReason::kSchemaVersion), 1u);
}

TEST(DdsPubSubTest, PublisherRefusesInvalidMessages) {
  const std::string tag = UniqueTag("inv");
  auto p = MakeParticipant(26, tag);
  ASSERT_TRUE(p);
  auto pub = Must(SegmentPublisher::Create(p));
  ASSERT_TRUE(pub);
  Segment s = MakeSegment(10, 0);
  s.log_probs[2] = std::numeric_limits<float>::infinity();
  Status st = pub->Publish(s);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("non_finite"), std::string::npos) << st.message();
  EXPECT_EQ(pub->stats().invalid, 1u);
  EXPECT_EQ(pub->stats().published, 0u);
}

TEST(DdsPubSubTest, TwoRunTagsOnOneDomainDoNotMix) {
  const std::string tag_a = UniqueTag("runA"), tag_b = UniqueTag("runB");
  auto pa = MakeParticipant(27, tag_a), pb = MakeParticipant(27, tag_b);
  ASSERT_TRUE(pa && pb);
  auto sub_b = Must(SegmentSubscriber::Create(pb));
  auto wsub_b = Must(WeightsSubscriber::Create(pb));
  auto sub_a = Must(SegmentSubscriber::Create(pa));
  auto pub_a = Must(SegmentPublisher::Create(pa));
  auto wpub_a = Must(WeightsPublisher::Create(pa));
  ASSERT_TRUE(sub_a && sub_b && wsub_b && pub_a && wpub_a);
  ASSERT_TRUE(pub_a->WaitForSubscribers(1, 5s).ok());
  ASSERT_TRUE(pub_a->Publish(MakeSegment(50, 0)).ok());
  ASSERT_TRUE(wpub_a->Publish(MakeWeights(1)).ok());
  EXPECT_EQ(TakeN(*sub_a, 1).size(), 1u);  // run A's own reader gets it
  std::vector<Segment> got;
  std::vector<PolicyWeights> gw;
  EXPECT_EQ(sub_b->Take(&got, 10, 300ms).value(), 0u);
  EXPECT_EQ(wsub_b->Take(&gw, 10, 100ms).value(), 0u);
  EXPECT_EQ(sub_b->matched_publishers(), 0u);
  EXPECT_EQ(pub_a->matched_subscribers(), 1u);
  EXPECT_EQ(sub_b->rejected_total(), 0u);  // never even saw them
}

TEST(DdsPubSubTest, TwoDomainsDoNotMix) {
  const std::string tag = UniqueTag("dom");  // same tag, different domains
  auto p1 = MakeParticipant(28, tag), p2 = MakeParticipant(29, tag);
  ASSERT_TRUE(p1 && p2);
  auto sub2 = Must(WeightsSubscriber::Create(p2));
  auto sub1 = Must(WeightsSubscriber::Create(p1));
  auto pub1 = Must(WeightsPublisher::Create(p1));
  ASSERT_TRUE(sub1 && sub2 && pub1);
  ASSERT_TRUE(pub1->Publish(MakeWeights(4)).ok());
  EXPECT_EQ(TakeN(*sub1, 1).size(), 1u);
  std::vector<PolicyWeights> got;
  EXPECT_EQ(sub2->Take(&got, 1, 500ms).value(), 0u);
  EXPECT_EQ(sub2->matched_publishers(), 0u);
  EXPECT_EQ(pub1->matched_subscribers(), 1u);
}

TEST(DdsPubSubTest, TakeTimesOutPromptlyWithNothing) {
  const std::string tag = UniqueTag("to");
  auto p = MakeParticipant(30, tag);
  ASSERT_TRUE(p);
  auto sub = Must(SegmentSubscriber::Create(p));
  ASSERT_TRUE(sub);
  std::vector<Segment> got;
  auto t0 = std::chrono::steady_clock::now();
  auto r = sub->Take(&got, 10, 200ms);
  auto dt = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value(), 0u);
  EXPECT_TRUE(got.empty());
  // It waits the whole timeout, and it returns: an upper bound far above any scheduling delay
  // (how promptly it returns is measured by BM_EmptyTake, not asserted here).
  EXPECT_GE(dt, 190ms);
  EXPECT_LT(dt, 20s);
  t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(sub->Take(&got, 10, 0ms).value(), 0u);  // no wait at all
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s);
}

TEST(DdsPubSubTest, InterruptWakesABlockedTake) {
  const std::string tag = UniqueTag("intr");
  auto p = MakeParticipant(31, tag);
  ASSERT_TRUE(p);
  auto sub = Must(SegmentSubscriber::Create(p));
  ASSERT_TRUE(sub);
  std::thread t([&] {
    std::this_thread::sleep_for(100ms);
    sub->Interrupt();
  });
  std::vector<Segment> got;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(sub->Take(&got, 10, 120s).value(), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 60s) << "the interrupt did not wake it";
  t.join();
}

// Validation happens before a sample enters the reader's cache: a flood of invalid weights (a
// keep-last-1 topic) cannot push out the real sample.
TEST(DdsPubSubTest, AFloodOfInvalidWeightsDoesNotPushOutTheRealSample) {
  const std::string tag = UniqueTag("flood");
  auto p = MakeParticipant(33, tag), q = MakeParticipant(33, tag);
  ASSERT_TRUE(p && q);
  auto wsub = Must(WeightsSubscriber::Create(q));
  auto wpub = Must(WeightsPublisher::Create(p));
  ASSERT_TRUE(wsub && wpub);
  ASSERT_TRUE(wpub->WaitForSubscribers(1, 5s).ok());
  const dds_entity_t raw =
      RawWriter<truav_msg_PolicyWeights>(*p, TopicKind::kWeights, &truav_msg_PolicyWeights_desc);
  ASSERT_TRUE(wpub->Publish(MakeWeights(7, 5000)).ok());
  ASSERT_TRUE(wpub->WaitForAcknowledgements(5s).ok());
  PolicyWeights bad = MakeWeights(8, 5000);
  truav_msg_PolicyWeights c;
  Wire<PolicyWeights>::ToWire(bad, tag, 1, &c);
  c.checksum ^= 1;
  for (int i = 0; i < 200; ++i) ASSERT_EQ(dds_write(raw, &c), DDS_RETCODE_OK);
  ASSERT_EQ(dds_wait_for_acks(raw, DDS_SECS(5)), DDS_RETCODE_OK);
  std::vector<PolicyWeights> got;
  ASSERT_EQ(wsub->Take(&got, 4, 1s).value(), 1u);
  EXPECT_EQ(got[0].version, 7u);
  EXPECT_EQ(wsub->rejected(RejectReason::kChecksum), 200u);
}

// A weights reader with a payload check refuses samples whose policy bytes it cannot use before
// they enter its cache, counting them: a flood of them, valid on the wire, cannot push out the real
// sample. A short burst of usable samples after the real one does not either (the reader keeps
// the last kWeightsReaderDepth).
TEST(DdsPubSubTest, AFloodOfUnusableWeightsDoesNotPushOutTheRealSample) {
  const std::string tag = UniqueTag("payload");
  auto p = MakeParticipant(35, tag), q = MakeParticipant(35, tag);
  ASSERT_TRUE(p && q);
  SubscriberOptions options;
  options.weights_payload_check = [](std::string_view policy,
                                     uint64_t version) -> std::optional<std::string> {
    if (policy.substr(0, 4) == "good") return std::nullopt;
    return "not good (version " + std::to_string(version) + ")";
  };
  auto wsub = Must(WeightsSubscriber::Create(q, options));
  auto wpub = Must(WeightsPublisher::Create(p));
  ASSERT_TRUE(wsub && wpub);
  ASSERT_TRUE(wpub->WaitForSubscribers(1, 5s).ok());
  PolicyWeights real = MakeWeights(7, 5000);
  real.policy.replace(0, 4, "good");
  ASSERT_TRUE(wpub->Publish(real).ok());
  const dds_entity_t raw =
      RawWriter<truav_msg_PolicyWeights>(*p, TopicKind::kWeights, &truav_msg_PolicyWeights_desc);
  PolicyWeights bad = MakeWeights(8, 5000);
  truav_msg_PolicyWeights c;
  Wire<PolicyWeights>::ToWire(bad, tag, 1, &c);
  for (int i = 0; i < 300; ++i) ASSERT_EQ(dds_write(raw, &c), DDS_RETCODE_OK);
  ASSERT_EQ(dds_wait_for_acks(raw, DDS_SECS(5)), DDS_RETCODE_OK);
  ASSERT_TRUE(wpub->WaitForAcknowledgements(5s).ok());
  std::vector<PolicyWeights> got;
  ASSERT_EQ(wsub->Take(&got, 64, 1s).value(), 1u);
  EXPECT_EQ(got[0].version, 7u);
  EXPECT_EQ(wsub->rejected(RejectReason::kPayload), 300u);
  EXPECT_EQ(wsub->rejected_total(), 300u);
  // Usable samples after the real one: the last kWeightsReaderDepth are kept, the real among them.
  ASSERT_TRUE(wpub->Publish(real).ok());
  PolicyWeights usable = MakeWeights(9, 5000);
  usable.policy.replace(0, 4, "good");
  Wire<PolicyWeights>::ToWire(usable, tag, 1, &c);
  for (int i = 0; i < kWeightsReaderDepth - 1; ++i) ASSERT_EQ(dds_write(raw, &c), DDS_RETCODE_OK);
  ASSERT_EQ(dds_wait_for_acks(raw, DDS_SECS(5)), DDS_RETCODE_OK);
  ASSERT_TRUE(wpub->WaitForAcknowledgements(5s).ok());
  got.clear();
  ASSERT_EQ(wsub->Take(&got, 64, 1s).value(), static_cast<size_t>(kWeightsReaderDepth));
  EXPECT_EQ(got.front().version, 7u);
  EXPECT_EQ(got.back().version, 9u);
}

TEST(DdsParticipantTest, ErrorsAreValues) {
  ParticipantOptions o;
  o.domain_id = 33;
  o.run_tag = "bad tag!";
  auto p = Participant::Create(o);
  EXPECT_FALSE(p.ok());
  o.run_tag = UniqueTag("cfg");
  o.config =
      "<CycloneDDS><Domain><General><NoSuchElement>1</NoSuchElement></General></Domain>"
      "</CycloneDDS>";
  p = Participant::Create(o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("Error (-1)"), std::string::npos) << p.message();  // dds_strretcode
  o.domain_id = 1000;
  EXPECT_FALSE(Participant::Create(o).ok());
}

TEST(DdsParticipantTest, DeployConfigsAreAcceptedByCyclone) {
  // The local file as is; the multi-host example with this host as interface and only peer.
  auto local = ReadConfigFile(DefaultLocalConfigPath());
  ASSERT_TRUE(local.ok()) << local.message();
  ParticipantOptions o;
  o.domain_id = 34;
  o.run_tag = UniqueTag("cfgl");
  o.config = local.value();
  EXPECT_TRUE(Participant::Create(o).ok());
  std::string example = DefaultLocalConfigPath();
  example.replace(example.find("cyclonedds-local.xml"), std::string::npos,
                  "cyclonedds-multihost.xml.example");
  auto mh = ReadConfigFile(example);
  ASSERT_TRUE(mh.ok()) << mh.message();
  std::string xml = mh.value();
  for (const char* ip : {"192.168.1.10", "192.168.1.11", "192.168.1.12"})
    for (size_t at; (at = xml.find(ip)) != std::string::npos;)
      xml.replace(at, strlen(ip), "127.0.0.1");
  o.domain_id = 35;
  o.config = xml;
  auto p = Participant::Create(o);
  EXPECT_TRUE(p.ok()) << p.message();
}

TEST(DdsConfigTest, UseDefaultConfigIfUnset) {
  const char* old = std::getenv("CYCLONEDDS_URI");
  const std::string saved = old ? old : "";
  unsetenv("CYCLONEDDS_URI");
  auto uri = UseDefaultConfigIfUnset();
  ASSERT_TRUE(uri.ok()) << uri.message();
  EXPECT_EQ(uri.value(), "file://" + DefaultLocalConfigPath());
  EXPECT_EQ(std::string(std::getenv("CYCLONEDDS_URI")), uri.value());
  setenv("CYCLONEDDS_URI", "file:///somewhere/else.xml", 1);
  EXPECT_EQ(UseDefaultConfigIfUnset().value(), "file:///somewhere/else.xml");  // user's wins
  unsetenv("CYCLONEDDS_URI");
  EXPECT_FALSE(UseDefaultConfigIfUnset("/nonexistent/cyclonedds.xml").ok());
  if (!saved.empty())
    setenv("CYCLONEDDS_URI", saved.c_str(), 1);
  else
    unsetenv("CYCLONEDDS_URI");
}

TEST(DdsConfigTest, BaseConfigIsTheUsersWhenSet) {
  const char* old = std::getenv("CYCLONEDDS_URI");
  const std::string saved = old ? old : "";
  setenv("CYCLONEDDS_URI", "file:///somewhere/else.xml", 1);
  EXPECT_EQ(BaseConfigUri(), "file:///somewhere/else.xml");
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(BaseConfigUri(), "file://" + DefaultLocalConfigPath());
  if (!saved.empty()) setenv("CYCLONEDDS_URI", saved.c_str(), 1);
}

// One process, one configuration per domain: a second participant asking for another is refused
// (Cyclone would silently keep the first).
TEST(DdsParticipantTest, ADomainKeepsItsConfigurationInAProcess) {
  ParticipantOptions o;
  o.domain_id = 38;
  o.run_tag = UniqueTag("dcfg");
  o.config = testing::LocalConfigUri();
  auto first = Participant::Create(o);
  ASSERT_TRUE(first.ok()) << first.message();
  auto same = Participant::Create(o);
  EXPECT_TRUE(same.ok()) << same.message();
  o.config =
      "<CycloneDDS><Domain><General><AllowMulticast>false</AllowMulticast></General>"
      "</Domain></CycloneDDS>";
  auto other = Participant::Create(o);
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.message().find("DDS domain 38 already exists in this process with another "
                                 "configuration"),
            std::string::npos)
      << other.message();
}

TEST(DdsPubSubTest, WaitingForPeersThatNeverComeTimesOutNamingTheCount) {
  auto p = testing::MakeParticipant(39, UniqueTag("alone"));
  ASSERT_TRUE(p);
  auto sub = testing::Must(SegmentSubscriber::Create(p));
  auto pub = testing::Must(WeightsPublisher::Create(p));
  ASSERT_TRUE(sub && pub);
  Status s = sub->WaitForPublishers(1, std::chrono::milliseconds(50));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("timed out waiting for 1 publisher(s) on truav/"), std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("(0 matched)"), std::string::npos) << s.message();
  s = pub->WaitForSubscribers(2, std::chrono::milliseconds(50));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("timed out waiting for 2 subscriber(s)"), std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace truav::dds

namespace truav::dds {
namespace {

using namespace std::chrono_literals;
using testing::LocalConfigUri;
using testing::UniqueTag;

TEST(DdsDiscoveryTest, SeesParticipantsWithTheirUserData) {
  const std::string tag = UniqueTag("disc");
  auto make = [&](const std::string& ud) {
    ParticipantOptions o;
    o.domain_id = 36;
    o.run_tag = tag;
    o.config = LocalConfigUri();
    o.user_data = ud;
    return Participant::Create(o);
  };
  auto learner = make("truav-learner " + tag), actor = make("truav-actor " + tag + " 0");
  ASSERT_TRUE(learner.ok() && actor.ok());
  auto disc = Participant::Create(ParticipantOptions{36, tag, LocalConfigUri(), "monitor"});
  ASSERT_TRUE(disc.ok());
  auto d = ParticipantDiscovery::Create(disc.value());
  ASSERT_TRUE(d.ok()) << d.message();
  auto alive = d.value()->Alive();
  ASSERT_TRUE(alive.ok()) << alive.message();
  int learners = 0, actors = 0, selves = 0;
  for (const auto& p : alive.value()) {
    learners += p.user_data == "truav-learner " + tag;
    actors += p.user_data == "truav-actor " + tag + " 0";
    selves += p.self;
    EXPECT_EQ(p.guid.size(), 32u);
  }
  EXPECT_EQ(learners, 1);
  EXPECT_EQ(actors, 1);
  EXPECT_EQ(selves, 1);
}

TEST(DdsPubSubTest, TakeWithInfiniteTimeoutReturnsAvailableData) {
  const std::string tag = UniqueTag("inf");
  auto p = testing::MakeParticipant(37, tag);
  ASSERT_TRUE(p);
  auto sub = testing::Must(WeightsSubscriber::Create(p));
  auto pub = testing::Must(WeightsPublisher::Create(p));
  ASSERT_TRUE(sub && pub);
  ASSERT_TRUE(pub->Publish(testing::MakeWeights(1, 10)).ok());
  std::vector<PolicyWeights> got;
  auto r = sub->Take(&got, 1, Duration::max());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value(), 1u);
}

}  // namespace
}  // namespace truav::dds
