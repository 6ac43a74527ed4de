// Real DDS between two processes over loopback (the peer helper, tests/dds/peer.cc), with the
// loopback-only deploy/cyclonedds-local.xml. Each test uses its own domain id and run tag and
// kills its child on exit.
#include <gtest/gtest.h>

#include "common/dds/dds.h"
#include "test_util.h"

#ifndef TRUAV_DDS_TEST_PEER
#error "TRUAV_DDS_TEST_PEER (path of truav_dds_test_peer) must be defined"
#endif

namespace truav::dds {
namespace {

using namespace std::chrono_literals;
using testing::Child;
using testing::MakeParticipant;
using testing::Must;
using testing::UniqueTag;

TEST(DdsCrossProcessTest, LateJoiningActorGetsCurrentWeightsAtOnce) {
  const std::string tag = UniqueTag("xw");
  Child learner({TRUAV_DDS_TEST_PEER, "weights", "40", tag, "3"});
  ASSERT_TRUE(learner.started());
  ASSERT_EQ(learner.ReadLine(20s), "ready");  // versions 1..3 published, nobody listening yet
  auto p = MakeParticipant(40, tag);
  ASSERT_TRUE(p);
  auto sub = Must(WeightsSubscriber::Create(p));
  ASSERT_TRUE(sub);
  // The peer publishes nothing after "ready": what arrives is the writer's history.
  std::vector<PolicyWeights> got;
  ASSERT_TRUE(sub->Take(&got, 10, 30s).ok());
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].version, 3u);
  EXPECT_EQ(got[0].policy, std::string(100000, static_cast<char>(3)));
  EXPECT_EQ(learner.Finish(10s), 0);
}

TEST(DdsCrossProcessTest, SegmentsStreamInOrderOverLoopback) {
  const std::string tag = UniqueTag("xs");
  auto p = MakeParticipant(41, tag);
  ASSERT_TRUE(p);
  auto sub = Must(SegmentSubscriber::Create(p));
  ASSERT_TRUE(sub);
  Child actor({TRUAV_DDS_TEST_PEER, "segments", "41", tag, "300", "200"});
  ASSERT_TRUE(actor.started());
  ASSERT_EQ(actor.ReadLine(20s), "matched");
  std::vector<Segment> got;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (got.size() < 300 && std::chrono::steady_clock::now() < deadline)
    ASSERT_TRUE(sub->Take(&got, 300 - got.size(), 1s).ok());
  ASSERT_EQ(got.size(), 300u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].seq, i);
    EXPECT_EQ(got[i].num_steps, 200u);
    EXPECT_EQ(got[i].obs.size(), 200u * kObsDim);
    EXPECT_EQ(got[i].final_obs, std::vector<double>(kObsDim, 0.125));
  }
  EXPECT_EQ(actor.ReadLine(20s), "done 300");
  EXPECT_EQ(sub->rejected_total(), 0u);
  EXPECT_EQ(actor.Finish(10s), 0);
}

// A reader in another process that stops reading (a stalled third-party tool with the contract's
// QoS and a small cache) never blocks the segment writer: every one of its writes succeeds (a
// blocked write would fail after 1 s, and the peer would exit with an error).
TEST(DdsCrossProcessTest, AReaderThatDoesNotReadNeverBlocksTheSegmentWriter) {
  const std::string tag = UniqueTag("xslow");
  auto p = MakeParticipant(44, tag);
  ASSERT_TRUE(p);
  SubscriberOptions tiny;
  tiny.max_samples = 8;
  auto sub = Must(SegmentSubscriber::Create(p, tiny));
  ASSERT_TRUE(sub);
  Child actor({TRUAV_DDS_TEST_PEER, "segments", "44", tag, "300", "200"});
  ASSERT_TRUE(actor.started());
  ASSERT_EQ(actor.ReadLine(20s), "matched");
  EXPECT_EQ(actor.ReadLine(30s), "done 300");
  EXPECT_EQ(actor.Finish(10s), 0);
  std::vector<Segment> got;
  ASSERT_TRUE(sub->Take(&got, 300, 1s).ok());
  EXPECT_GE(got.size(), 8u);
  for (size_t i = 1; i < got.size(); ++i) EXPECT_GT(got[i].seq, got[i - 1].seq);  // in order
}

TEST(DdsCrossProcessTest, OtherDomainOrRunTagIsNotSeen) {
  const std::string tag = UniqueTag("xi");
  Child learner({TRUAV_DDS_TEST_PEER, "weights", "42", tag, "1"});
  ASSERT_TRUE(learner.started());
  ASSERT_EQ(learner.ReadLine(20s), "ready");
  auto other_domain = MakeParticipant(43, tag);
  auto other_tag = MakeParticipant(42, UniqueTag("xi_other"));
  auto same = MakeParticipant(42, tag);
  ASSERT_TRUE(other_domain && other_tag && same);
  auto sub_domain = Must(WeightsSubscriber::Create(other_domain));
  auto sub_tag = Must(WeightsSubscriber::Create(other_tag));
  auto sub_same = Must(WeightsSubscriber::Create(same));
  ASSERT_TRUE(sub_domain && sub_tag && sub_same);
  std::vector<PolicyWeights> got;
  ASSERT_TRUE(sub_same->Take(&got, 1, 10s).ok());  // the control: the run itself is reachable
  ASSERT_EQ(got.size(), 1u);
  got.clear();
  EXPECT_EQ(sub_domain->Take(&got, 1, 1s).value(), 0u);
  EXPECT_EQ(sub_tag->Take(&got, 1, 200ms).value(), 0u);
  EXPECT_EQ(sub_domain->matched_publishers(), 0u);
  EXPECT_EQ(sub_tag->matched_publishers(), 0u);
  EXPECT_EQ(sub_domain->rejected_total() + sub_tag->rejected_total(), 0u);
  EXPECT_EQ(learner.Finish(10s), 0);
}

}  // namespace
}  // namespace truav::dds
