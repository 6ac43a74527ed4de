// The actor and learner loops over InMemoryChannel (no DDS): what an actor sends per policy
// version, how the learner gathers segments (lag bound, duplicates, shapes), the learner process
// end to end with checkpoint and resume, and the dist config rules.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <limits>
#include <set>
#include <thread>

#include "actor/actor.h"
#include "common/config/load.h"
#include "common/monitor/monitor.h"
#include "common/policy/policy_file.h"
#include "common/proc/process.h"
#include "common/sim/params.h"
#include "dist_test_util.h"
#include "learner/checkpoint.h"
#include "learner/criterion.h"
#include "learner/dds_experience_source.h"
#include "learner/learner_process.h"
#include "learner/metrics_csv.h"

namespace truav::learner {
namespace {

using namespace std::chrono_literals;
using dds::InMemoryChannel;
using testing::TempDir;

config::RunConfig SmallConfig() {
  StatusOr<config::RunConfig> c =
      config::LoadRunConfig(TRUAV_DIST_TEST_CONFIG, {"sim", "learn", "dist"});
  EXPECT_TRUE(c.ok()) << c.message();
  return c.value();
}

dds::PolicyWeights WeightsOf(const policy::Policy& policy, uint64_t version, uint64_t session = 1) {
  learn::PolicyState p = policy.ToProto();
  p.set_version(version);
  StatusOr<policy::Policy> v = policy::Policy::FromProto(p);
  EXPECT_TRUE(v.ok());
  dds::PolicyWeights w;
  w.version = version;
  w.iteration = version;
  w.policy = policy::EncodePolicy(v.value());
  w.checksum = dds::Checksum64(w.policy);
  w.learner_session = session;
  return w;
}

policy::Policy PolicyWithVersion(const policy::Policy& policy, uint64_t version) {
  learn::PolicyState p = policy.ToProto();
  p.set_version(version);
  return policy::Policy::FromProto(p).value();
}

struct ActorRig {
  explicit ActorRig(const config::RunConfig& c, uint32_t id = 3, uint64_t incarnation = 100,
                    const dds::Clock* clock = &dds::SystemClock::Instance())
      : options(actor::OptionsFromConfig(c, id)) {
    options.incarnation = incarnation;
    a = std::make_unique<actor::Actor>(sim::MakeTrainingParams(c), options, &weights, &segments,
                                       &status, clock);
  }
  actor::ActorOptions options;
  InMemoryChannel<dds::PolicyWeights> weights{16, true};
  InMemoryChannel<dds::Segment> segments;
  InMemoryChannel<dds::ActorStatus> status;
  std::unique_ptr<actor::Actor> a;
};

TEST(ActorTest, OneSegmentPerInstancePerVersionThenWaits) {
  const config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  ActorRig rig(c);
  const int n = c.dist().envs_per_actor(), T = c.learn().steps_per_rollout();
  ASSERT_TRUE(rig.weights.Publish(WeightsOf(l.policy(), 7)).ok());
  std::atomic<bool> stop{false};
  ASSERT_TRUE(rig.a->AwaitPolicy(stop).value());
  EXPECT_EQ(rig.a->policy_version(), 7u);
  rig.a->Rollout();
  std::vector<dds::Segment> got;
  ASSERT_EQ(rig.segments.Take(&got, 1000, 0s).value(), static_cast<size_t>(n));
  std::set<uint32_t> instances;
  for (const dds::Segment& s : got) {
    instances.insert(s.env_instance);
    EXPECT_EQ(s.actor_id, 3u);
    EXPECT_EQ(s.policy_version, 7u);
    EXPECT_EQ(s.seq, 0u);
    EXPECT_EQ(s.incarnation, 100u);
    EXPECT_EQ(s.num_steps, static_cast<uint32_t>(T));
    EXPECT_EQ(s.obs.size(), static_cast<size_t>(T) * dds::kObsDim);
    EXPECT_EQ(s.actions.size(), static_cast<size_t>(T) * dds::kActDim);
    int truncated = 0, ended = 0;
    for (uint8_t f : s.step_flags) {
      truncated += f == dds::kStepTruncated;
      ended += f != 0;
    }
    EXPECT_EQ(s.final_obs.size(), static_cast<size_t>(truncated) * dds::kObsDim);
    EXPECT_EQ(s.episode_returns.size(), static_cast<size_t>(ended));
    EXPECT_EQ(s.next_obs.size(), static_cast<size_t>(dds::kObsDim));
  }
  EXPECT_EQ(instances.size(), static_cast<size_t>(n));
  // Lag 0: this version is used up; with stop set the wait returns false instead of rolling out.
  stop = true;
  EXPECT_FALSE(rig.a->AwaitPolicy(stop).value());
  stop = false;
  // A lower version of a new learner session (a resumed learner) is taken; seq keeps counting.
  ASSERT_TRUE(rig.weights.Publish(WeightsOf(l.policy(), 2, 2)).ok());
  ASSERT_TRUE(rig.a->AwaitPolicy(stop).value());
  EXPECT_EQ(rig.a->policy_version(), 2u);
  rig.a->Rollout();
  got.clear();
  ASSERT_EQ(rig.segments.Take(&got, 1000, 0s).value(), static_cast<size_t>(n));
  EXPECT_EQ(got[0].policy_version, 2u);
  EXPECT_EQ(got[0].seq, 1u);
  EXPECT_EQ(rig.a->counters().env_steps, static_cast<uint64_t>(2 * n * T));
}

TEST(ActorTest, LagBoundAllowsLagPlusOneRolloutsPerVersion) {
  config::RunConfig c = SmallConfig();
  c.mutable_dist()->set_max_policy_lag(2);
  learner::Learner l(c.learn());
  ActorRig rig(c);
  ASSERT_TRUE(rig.weights.Publish(WeightsOf(l.policy(), 0)).ok());
  std::atomic<bool> stop{false};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(rig.a->AwaitPolicy(stop).value()) << i;
    rig.a->Rollout();
  }
  stop = true;
  EXPECT_FALSE(rig.a->AwaitPolicy(stop).value());
  EXPECT_EQ(rig.a->counters().rollouts, 3u);
}

// Only weights newer than every version of their learner session the actor has had, and agreeing
// with their payload, are adopted (any version of a session never seen): replays and forgeries
// are refused and counted.
TEST(ActorTest, RefusesReplayedOrMismatchedWeightsAdoptsANewSession) {
  const config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  ActorRig rig(c);
  std::atomic<bool> stop{false};
  ASSERT_TRUE(rig.weights.Publish(WeightsOf(l.policy(), 7, 1)).ok());
  ASSERT_TRUE(rig.a->AwaitPolicy(stop).value());
  rig.a->Rollout();  // lag 0: version 7 is used up
  auto offer = [&](const dds::PolicyWeights& w) {
    ASSERT_TRUE(rig.weights.Publish(w).ok());
    stop = true;  // take what arrived, do not wait
    (void)rig.a->AwaitPolicy(stop);
    stop = false;
  };
  offer(WeightsOf(l.policy(), 5, 1));  // a replay of an older version of this session
  EXPECT_EQ(rig.a->policy_version(), 7u);
  dds::PolicyWeights forged = WeightsOf(l.policy(), 8, 1);
  forged.version = 9;  // the payload says 8
  offer(forged);
  EXPECT_EQ(rig.a->policy_version(), 7u);
  EXPECT_EQ(rig.a->counters().weights_not_newer, 2u);
  offer(WeightsOf(l.policy(), 3, 2));  // a resumed learner: a new session, a lower version
  EXPECT_EQ(rig.a->policy_version(), 3u);
  offer(WeightsOf(l.policy(), 7, 1));  // the earlier session's last version again
  EXPECT_EQ(rig.a->policy_version(), 3u);
  EXPECT_EQ(rig.a->counters().weights_not_newer, 3u);
  rig.a->Rollout();  // version 3 is used up ...
  ASSERT_TRUE(rig.weights.Publish(WeightsOf(l.policy(), 3, 2)).ok());
  EXPECT_TRUE(rig.a->AwaitPolicy(stop).value());  // ... and granted again by a repeat
  EXPECT_EQ(rig.a->counters().weights_not_newer, 3u);
  rig.a->PublishStatus();
  std::vector<dds::ActorStatus> st;
  // The last status is the one just published (a periodic one may precede it on a slow machine).
  ASSERT_GE(rig.status.Take(&st, 10, 0s).value(), 1u);
  EXPECT_EQ(st.back().weights_not_newer, 3u);
  EXPECT_EQ(st.back().messages_rejected, 3u);
}

// No single weights sample keeps an actor from the real learner: after each kind of forgery the
// real learner's next version of its session, or its weights under a new session (what the
// learner announces when it keeps dropping the actor's segments), is adopted.
TEST(ActorTest, TheRealLearnersNextVersionOrSessionWinsOverAnySingleForgedSample) {
  const config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  ActorRig rig(c);
  std::atomic<bool> stop{true};  // take what arrived, do not wait
  auto offer = [&](const dds::PolicyWeights& w) {
    ASSERT_TRUE(rig.weights.Publish(w).ok());
    (void)rig.a->AwaitPolicy(stop);
  };
  offer(WeightsOf(l.policy(), 10, 1));
  ASSERT_EQ(rig.a->policy_version(), 10u);
  // The learner's own bytes under a fresh session: adopted, but the learner's next version of
  // its own session wins.
  offer(WeightsOf(l.policy(), 10, 0xf0f0));
  EXPECT_EQ(rig.a->policy_version(), 10u);
  offer(WeightsOf(l.policy(), 11, 1));
  EXPECT_EQ(rig.a->policy_version(), 11u);
  // The observed session and the next version, or a version far ahead: adopted; the learner
  // announces its current weights under a new session, which wins.
  for (uint64_t forged : {12u, 1011u}) {
    offer(WeightsOf(l.policy(), forged, 1));
    EXPECT_EQ(rig.a->policy_version(), forged);
    offer(WeightsOf(l.policy(), 11, 1));  // the real version again: refused
    EXPECT_EQ(rig.a->policy_version(), forged);
    offer(WeightsOf(l.policy(), 11, 100 + forged));
    EXPECT_EQ(rig.a->policy_version(), 11u) << forged;
    offer(WeightsOf(l.policy(), 12, 100 + forged));  // and its next version as usual
    EXPECT_EQ(rig.a->policy_version(), 12u) << forged;
  }
}

// A flood of exact replays of the current sample buys at most lag + 1 more rollouts per
// repeat_grant_wait of waiting, however many there are; the learner's own repeat (after a whole
// weights_wait_timeout_s without segments) is granted at once.
TEST(ActorTest, AFloodOfRepeatsGrantsRolloutsOnlyOncePerWait) {
  const config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  dds::ManualClock clock;
  ActorRig rig(c, 3, 100, &clock);
  std::atomic<bool> stop{true};
  const dds::PolicyWeights w = WeightsOf(l.policy(), 4, 1);
  ASSERT_TRUE(rig.weights.Publish(w).ok());
  ASSERT_TRUE(rig.a->AwaitPolicy(stop).value());
  rig.a->Rollout();
  const auto wait = rig.options.repeat_grant_wait;
  ASSERT_GT(wait, dds::Duration::zero());
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 100; ++i) {
      ASSERT_TRUE(rig.weights.Publish(w).ok());
      EXPECT_FALSE(rig.a->AwaitPolicy(stop).value()) << "granted before the wait, " << i;
    }
    clock.Advance(wait);
    ASSERT_TRUE(rig.a->AwaitPolicy(stop).value()) << round;
    rig.a->Rollout();
  }
  EXPECT_EQ(rig.a->counters().rollouts, 4u);
  EXPECT_EQ(rig.a->counters().weights_not_newer, 0u);  // a repeat is no reject
}

TEST(ActorTest, UndecodableWeightsAreRefusedAndCounted) {
  const config::RunConfig c = SmallConfig();
  ActorRig rig(c);
  dds::PolicyWeights w;
  w.version = 1;
  w.learner_session = 1;
  w.policy = "not a policy";
  ASSERT_TRUE(rig.weights.Publish(w).ok());
  std::atomic<bool> stop{true};
  EXPECT_FALSE(rig.a->AwaitPolicy(stop).value());
  EXPECT_FALSE(rig.a->has_policy());
  EXPECT_EQ(rig.a->counters().weights_refused, 1u);
  rig.a->PublishStatus();
  std::vector<dds::ActorStatus> st;
  ASSERT_GE(rig.status.Take(&st, 10, 0s).value(), 1u);
  EXPECT_EQ(st.back().messages_rejected, 1u);
  EXPECT_EQ(st.back().weights_undecodable, 1u);
}

// A segment of 6 steps: terminated at step 1, truncated at step 4 (final_obs row 7s).
dds::Segment HandSegment(uint64_t version, uint64_t seq, uint32_t actor = 1, uint32_t env = 0) {
  dds::Segment s;
  s.incarnation = 42;
  s.actor_id = actor;
  s.env_instance = env;
  s.policy_version = version;
  s.seq = seq;
  s.num_steps = 6;
  for (int i = 0; i < 6 * dds::kObsDim; ++i) s.obs.push_back(i);
  for (int i = 0; i < 6 * dds::kActDim; ++i) s.actions.push_back(0.01 * i);
  s.log_probs = {-1, -2, -3, -4, -5, -6};
  s.rewards = {1, 2, 3, 4, 5, 6};
  s.step_flags = {0, dds::kStepTerminated, 0, 0, dds::kStepTruncated, 0};
  s.final_obs.assign(dds::kObsDim, 7.0);
  s.next_obs.assign(dds::kObsDim, -3.0);
  s.episode_returns = {3, 12};
  s.episode_lengths = {2, 3};
  s.episode_success = {0, 1};
  return s;
}

// The segment's log_probs as `policy` gives them for its observations and actions.
dds::Segment Signed(dds::Segment s, policy::Policy policy) {
  policy.LogProb(s.obs.data(), static_cast<int>(s.num_steps), s.actions.data(), s.log_probs.data());
  return s;
}

TEST(GatherTest, ExpandSegmentFillsRowsFlagsFinalAndLastObservation) {
  learner::SegmentBatch b;
  b.Resize(2, 6);
  ExpandSegment(HandSegment(4, 0), 1, &b);
  const int k0 = 6;  // first row of slot 1
  EXPECT_EQ(b.obs[k0 * dds::kObsDim], 0.0);
  EXPECT_EQ(b.obs[(k0 + 5) * dds::kObsDim + 11], 5 * dds::kObsDim + 11.0);
  EXPECT_EQ(b.reward[k0 + 3], 4.0);
  EXPECT_EQ(b.log_prob[k0 + 5], -6.0);
  EXPECT_EQ(b.terminated[k0 + 1], 1);
  EXPECT_EQ(b.truncated[k0 + 4], 1);
  EXPECT_EQ(b.truncated[k0 + 1] + b.terminated[k0 + 4] + b.terminated[k0] + b.truncated[k0], 0);
  EXPECT_EQ(b.final_obs[(k0 + 4) * dds::kObsDim + 5], 7.0);
  EXPECT_EQ(b.final_obs[(k0 + 1) * dds::kObsDim + 5], 0.0);
  EXPECT_EQ(b.last_obs[dds::kObsDim + 2], -3.0);
  EXPECT_EQ(b.policy_version[1], 4u);
  ASSERT_EQ(b.episodes.size(), 2u);
  EXPECT_TRUE(b.episodes[0].terminated);
  EXPECT_EQ(b.episodes[1].length, 3);
  EXPECT_FALSE(b.episodes[1].terminated);
}

TEST(GatherTest, DropsStaleAheadDuplicateJumpMismatchAndWrongLengthKeepsExtras) {
  config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  InMemoryChannel<dds::Segment> ch;
  std::atomic<bool> stop{false};
  GatherOptions o;
  o.num_segments = 2;
  o.steps = 6;
  o.max_policy_lag = 1;
  DdsExperienceSource src(&ch, o, &dds::SystemClock::Instance(), &stop);
  auto v = [&](uint64_t k) { return PolicyWithVersion(l.policy(), k); };
  auto seg = [&](uint64_t version, uint64_t seq, uint32_t actor, uint32_t env) {
    return Signed(HandSegment(version, seq, actor, env), v(version));
  };
  learner::SegmentBatch b;
  // Version 4 is published (so its policy is known), then version 5.
  ASSERT_TRUE(ch.Publish(seg(4, 10, 1, 2)).ok());
  ASSERT_TRUE(ch.Publish(seg(4, 0, 2, 1)).ok());
  ASSERT_TRUE(src.Collect(v(4), &b).ok());
  ASSERT_TRUE(ch.Publish(seg(3, 0, 1, 0)).ok());   // stale (5 - 3 > 1)
  ASSERT_TRUE(ch.Publish(seg(6, 0, 1, 1)).ok());   // ahead
  ASSERT_TRUE(ch.Publish(seg(4, 10, 1, 2)).ok());  // duplicate
  dds::Segment shorter = seg(5, 0, 2, 0);
  shorter.num_steps = 5;
  ASSERT_TRUE(ch.Publish(shorter).ok());                              // wrong length
  ASSERT_TRUE(ch.Publish(seg(5, 11 + dds::kMaxSeqStep, 1, 2)).ok());  // seq jump
  dds::Segment lie = seg(5, 0, 3, 0);
  lie.log_probs[2] += 0.5;  // not what policy 5 gives
  ASSERT_TRUE(ch.Publish(lie).ok());
  ASSERT_TRUE(ch.Publish(seg(5, 11, 1, 2)).ok());  // ok: the jump did not move the mark
  ASSERT_TRUE(ch.Publish(seg(4, 1, 2, 1)).ok());   // ok (lag 1)
  ASSERT_TRUE(ch.Publish(seg(5, 12, 1, 2)).ok());  // ok, kept for the next batch
  ASSERT_TRUE(src.Collect(v(5), &b).ok());
  EXPECT_EQ(b.policy_version, (std::vector<uint64_t>{5, 4}));
  EXPECT_EQ(src.counters().stale, 1u);
  EXPECT_EQ(src.counters().ahead, 1u);
  EXPECT_EQ(src.counters().duplicate, 1u);
  EXPECT_EQ(src.counters().wrong_shape, 1u);
  EXPECT_EQ(src.counters().seq_jump, 1u);
  EXPECT_EQ(src.counters().logprob_mismatch, 1u);
  EXPECT_EQ(src.counters().dropped(), 6u);
  // Version 7: the kept v5 segment is now stale; a fresh one completes the batch after it.
  ASSERT_TRUE(ch.Publish(seg(6, 13, 1, 2)).ok());  // version 6 was never published here: stale
  ASSERT_TRUE(ch.Publish(seg(7, 14, 1, 2)).ok());
  // A restarted actor (another incarnation) starts its stream at seq 0 again.
  dds::Segment restarted = seg(7, 0, 1, 2);
  restarted.incarnation = 43;
  ASSERT_TRUE(ch.Publish(restarted).ok());
  ASSERT_TRUE(src.Collect(v(7), &b).ok());
  EXPECT_EQ(b.policy_version, (std::vector<uint64_t>{7, 7}));
  EXPECT_EQ(src.counters().stale, 3u);
  EXPECT_EQ(src.counters().used, 6u);
  // A stop request ends a wait for data.
  stop = true;
  EXPECT_FALSE(src.Collect(v(7), &b).ok());
  EXPECT_TRUE(src.stopped());
}

// A segment sampled by another policy than the one it names is dropped, however plausible.
TEST(GatherTest, SegmentOfAnotherPolicyIsDroppedAsLogProbMismatch) {
  config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  config::LearnConfig other_cfg = c.learn();
  other_cfg.set_seed(c.learn().seed() + 99);
  learner::Learner other(other_cfg);
  InMemoryChannel<dds::Segment> ch;
  std::atomic<bool> stop{false};
  GatherOptions o;
  o.num_segments = 1;
  o.steps = 6;
  DdsExperienceSource src(&ch, o, &dds::SystemClock::Instance(), &stop);
  const policy::Policy v3 = PolicyWithVersion(l.policy(), 3);
  ASSERT_TRUE(ch.Publish(Signed(HandSegment(3, 0), PolicyWithVersion(other.policy(), 3))).ok());
  ASSERT_TRUE(ch.Publish(Signed(HandSegment(3, 1), v3)).ok());
  learner::SegmentBatch b;
  ASSERT_TRUE(src.Collect(v3, &b).ok());
  EXPECT_EQ(src.counters().logprob_mismatch, 1u);
  EXPECT_EQ(src.LastBatchKeys().at(0).seq, 1u);
}

// One segment with a real stream's key and seq + kMaxSeqStep cannot mute the stream: dropped, it
// does not move the stream's mark; admitted (its log_probs right), the real seqs below it that
// were never used are still taken. Each seq is used once.
TEST(GatherTest, AForgedSegmentFarAheadDoesNotShutTheRealStreamOut) {
  config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  InMemoryChannel<dds::Segment> ch;
  std::atomic<bool> stop{false};
  GatherOptions o;
  o.num_segments = 1;
  o.steps = 6;
  DdsExperienceSource src(&ch, o, &dds::SystemClock::Instance(), &stop);
  const policy::Policy v2 = PolicyWithVersion(l.policy(), 2);
  auto seg = [&](uint64_t seq) { return Signed(HandSegment(2, seq, 1, 0), v2); };
  learner::SegmentBatch b;
  auto next_seq = [&] {
    EXPECT_TRUE(src.Collect(v2, &b).ok());
    return src.LastBatchKeys().at(0).seq;
  };
  ASSERT_TRUE(ch.Publish(seg(5)).ok());
  EXPECT_EQ(next_seq(), 5u);
  dds::Segment forged = seg(5 + dds::kMaxSeqStep);
  forged.log_probs[0] += 1;  // dropped: its log_probs are wrong
  ASSERT_TRUE(ch.Publish(forged).ok());
  ASSERT_TRUE(ch.Publish(seg(6)).ok());
  EXPECT_EQ(next_seq(), 6u);
  EXPECT_EQ(src.counters().logprob_mismatch, 1u);
  // The mark is still 6: 1031 jumps 1025 past it (it would be fine after 1029).
  ASSERT_TRUE(ch.Publish(seg(7 + dds::kMaxSeqStep)).ok());
  // Admitted this time: the mark moves to 1030, the real 7 and 8 below it are still taken.
  ASSERT_TRUE(ch.Publish(seg(6 + dds::kMaxSeqStep)).ok());
  EXPECT_EQ(next_seq(), 6 + dds::kMaxSeqStep);
  EXPECT_EQ(src.counters().seq_jump, 1u);
  ASSERT_TRUE(ch.Publish(seg(7)).ok());
  EXPECT_EQ(next_seq(), 7u);
  // Replays of used seqs, above or below the mark, and a seq too far below it are duplicates.
  for (uint64_t q : {uint64_t{7}, uint64_t{5}, uint64_t{6 + dds::kMaxSeqStep}, uint64_t{6}})
    ASSERT_TRUE(ch.Publish(seg(q)).ok());
  ASSERT_TRUE(ch.Publish(seg(8)).ok());
  EXPECT_EQ(next_seq(), 8u);
  EXPECT_EQ(src.counters().duplicate, 4u);
  ASSERT_TRUE(ch.Publish(seg(2 * dds::kMaxSeqStep + 6)).ok());  // mark + 1024: admitted
  EXPECT_EQ(next_seq(), 2 * dds::kMaxSeqStep + 6);
  ASSERT_TRUE(ch.Publish(seg(9)).ok());  // 2 x 1024 - 3 below: out of the window
  ASSERT_TRUE(ch.Publish(seg(dds::kMaxSeqStep + 7)).ok());
  EXPECT_EQ(next_seq(), dds::kMaxSeqStep + 7);
  EXPECT_EQ(src.counters().duplicate, 5u);
}

// An actor whose segments are dropped for their policy for a whole period, none admitted, is
// named (to the learner, which announces its weights again); one admitted segment clears it.
// While a batch waits, on_wait reports why, at the heartbeat period.
TEST(GatherTest, NamesActorsOffThePolicyAndSaysWhyABatchWaits) {
  config::RunConfig c = SmallConfig();
  learner::Learner l(c.learn());
  InMemoryChannel<dds::Segment> ch;
  std::atomic<bool> stop{false};
  GatherOptions o;
  o.num_segments = 2;
  o.steps = 6;
  o.wait_report_period = 1h;  // heartbeats only
  o.heartbeat_period = 100ms;
  std::vector<WaitReport> reports;
  DdsExperienceSource src(&ch, o, &dds::SystemClock::Instance(), &stop, [&](const WaitReport& r) {
    reports.push_back(r);
    if (reports.size() >= 4) stop = true;
  });
  const policy::Policy v3 = PolicyWithVersion(l.policy(), 3);
  for (uint64_t q = 0; q < 3; ++q) {
    dds::Segment lie = Signed(HandSegment(3, q, 4, 0), v3);
    lie.log_probs[1] += 0.5;
    ASSERT_TRUE(ch.Publish(lie).ok());
  }
  ASSERT_TRUE(ch.Publish(Signed(HandSegment(4, 0, 5, 0), v3)).ok());  // ahead
  ASSERT_TRUE(ch.Publish(Signed(HandSegment(3, 0, 6, 0), v3)).ok());  // fine
  learner::SegmentBatch b;
  EXPECT_FALSE(src.Collect(v3, &b).ok());
  ASSERT_GE(reports.size(), 4u);
  for (const WaitReport& r : reports) EXPECT_FALSE(r.report);
  EXPECT_EQ(reports.back().have, 1);
  EXPECT_EQ(reports.back().reason,
            "4 segments dropped (log-prob mismatch 3, ahead 1), the last from actor 5; have 1/2");
  // Both dropping actors have been off the policy for more than 300 ms (4 heartbeats at least
  // 100 ms apart); actor 6 is fine.
  const auto off = src.OffPolicyActors(300ms);
  ASSERT_EQ(off.size(), 2u);
  EXPECT_EQ(off[0].first, 4u);
  EXPECT_EQ(off[0].second, "actor 4 (3 segments dropped, the last for log-prob mismatch)");
  EXPECT_EQ(off[1].first, 5u);
  EXPECT_TRUE(src.OffPolicyActors(1h).empty());
  // One admitted segment of actor 4 clears it; ForgetOffPolicy clears every actor.
  stop = false;
  ASSERT_TRUE(ch.Publish(Signed(HandSegment(3, 5, 4, 0), v3)).ok());
  ASSERT_TRUE(src.Collect(v3, &b).ok());
  ASSERT_EQ(src.OffPolicyActors(300ms).size(), 1u);
  EXPECT_EQ(src.OffPolicyActors(300ms)[0].first, 5u);
  src.ForgetOffPolicy();
  EXPECT_TRUE(src.OffPolicyActors(dds::Duration::zero()).empty());
  // Nothing at all arriving is said so too.
  reports.clear();
  EXPECT_FALSE(src.Collect(v3, &b).ok());
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back().reason.rfind("no segment received for ", 0), 0u)
      << reports.back().reason;
}

// The learner process with one actor in a thread, over in-memory channels.
struct LoopRig {
  // `incarnation`: the actor process's (a restarted actor has a new one).
  explicit LoopRig(const config::RunConfig& c, uint64_t incarnation = 100)
      : config(c), rig(c, 3, incarnation) {}
  Status RunLearner(learner::Learner& l, const std::string& dir, int64_t max_iterations) {
    LearnerProcessOptions o = OptionsFromConfig(config, dir);
    o.train.max_iterations = max_iterations;
    o.train.record_segments = true;
    LearnerIo io;
    io.segments = &rig.segments;
    io.weights = &rig.weights;
    io.metrics = &metrics;
    io.status = &rig.status;
    io.segments_invalid = [this] { return segments_invalid; };
    io.status_invalid = [] { return uint64_t{2}; };
    std::atomic<bool> actor_stop{false}, learner_stop{false};
    // spdlog makes its default logger on first use, inside libspdlog, which ThreadSanitizer does
    // not see synchronise; the programs log before they start threads, and so does this rig.
    (void)spdlog::default_logger_raw();
    std::thread actor([&] { (void)rig.a->Run(actor_stop); });
    Status s = learner::RunLearner(l, o, io, learner_stop);
    actor_stop = true;
    actor.join();
    return s;
  }
  config::RunConfig config;
  ActorRig rig;
  InMemoryChannel<dds::LearnerMetrics> metrics;
  uint64_t segments_invalid = 0;  // what the transport's validation reports
};

// A batch from actors comes in arrival order, so learn.scale_rewards (a running return per
// batch row) would mix streams: the distributed learner refuses it before it writes anything.
TEST(LearnerProcessTest, RefusesScaledRewardsBeforeWritingAnything) {
  config::RunConfig c = SmallConfig();
  c.mutable_learn()->set_scale_rewards(true);
  TempDir dir("scaled");
  StatusOr<learner::Learner> opened = OpenLearner(c, dir.path(), false);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(opened.message().rfind("learn.scale_rewards: not supported with actors over DDS", 0),
            0u)
      << opened.message();
  learner::Learner l(c.learn());
  LoopRig rig(c);
  const Status s = rig.RunLearner(l, dir.path(), 2);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.message();
  EXPECT_EQ(l.iteration(), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "metrics.csv"));
}

TEST(LearnerProcessTest, TrainsCheckpointsAndResumesWithoutUsingASegmentTwice) {
  const config::RunConfig c = SmallConfig();
  TempDir dir("loop");
  LoopRig rig(c);
  rig.segments_invalid = 5;
  StatusOr<learner::Learner> l = OpenLearner(c, dir.path(), false);
  ASSERT_TRUE(l.ok()) << l.message();
  ASSERT_TRUE(rig.RunLearner(l.value(), dir.path(), 3).ok());
  EXPECT_EQ(l.value().iteration(), 3);
  std::vector<dds::LearnerMetrics> all, m;
  (void)rig.metrics.Take(&all, 100, 0s);
  for (const dds::LearnerMetrics& x : all) {
    if (x.wait_reason.empty()) m.push_back(x);  // the iterations' samples (not heartbeats)
  }
  ASSERT_EQ(m.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(m[i].iteration, static_cast<uint64_t>(i + 1));
    EXPECT_EQ(m[i].env_steps, static_cast<uint64_t>((i + 1) * 4 * 50));
    EXPECT_EQ(m[i].segments_used, static_cast<uint64_t>((i + 1) * 4));
    EXPECT_EQ(m[i].actors_alive, 1u);
    // Every reject counter is on the topic, and segments_dropped is their sum.
    EXPECT_EQ(m[i].segments_invalid, 5u);
    EXPECT_EQ(m[i].status_invalid, 2u);
    EXPECT_EQ(m[i].segments_dropped, m[i].segments_invalid + m[i].segments_stale +
                                         m[i].segments_ahead + m[i].segments_duplicate +
                                         m[i].segments_seq_jump + m[i].segments_wrong_shape +
                                         m[i].segments_logprob_mismatch);
    EXPECT_EQ(m[i].segments_logprob_mismatch, 0u);  // the actor samples what it says
  }
  // The final checkpoint holds exactly the learner's state.
  StatusOr<learner::Learner> saved = learner::LoadLearner(CheckpointPath(dir.path()));
  ASSERT_TRUE(saved.ok());
  EXPECT_EQ(saved.value().ToProto().SerializeAsString(), l.value().ToProto().SerializeAsString());
  // Without --resume an existing checkpoint is refused.
  EXPECT_FALSE(OpenLearner(c, dir.path(), false).ok());

  // Rows of iterations past the checkpoint (a learner killed after writing them but before its
  // next checkpoint) and a torn line: the resumed learner redoes those iterations, once each.
  {
    const std::string rows3 = testing::ReadText(dir / "metrics.csv");
    const std::string row3 = rows3.substr(rows3.rfind('\n', rows3.size() - 2) + 1);
    std::ofstream(dir / "metrics.csv", std::ios::app)
        << "4" << row3.substr(1) << "5" << row3.substr(1) << "6,1,2,3";
  }
  StatusOr<learner::Learner> resumed = OpenLearner(c, dir.path(), true);
  ASSERT_TRUE(resumed.ok()) << resumed.message();
  EXPECT_EQ(resumed.value().iteration(), 3);
  LoopRig rig2(c, 1000);  // a new actor process: fresh environments, a new incarnation
  ASSERT_TRUE(rig2.RunLearner(resumed.value(), dir.path(), 5).ok());
  EXPECT_EQ(resumed.value().iteration(), 5);

  const auto rows = testing::ReadCsv(dir / "metrics.csv");
  ASSERT_EQ(rows.size(), 5u);  // header once, rows 1..5
  for (size_t i = 0; i < rows.size(); ++i)
    EXPECT_EQ(rows[i].at("iteration"), std::to_string(i + 1));
  const auto used = testing::ReadAudit(dir / "segments.csv");
  ASSERT_EQ(used.size(), 5u * 4u);
  std::set<std::tuple<unsigned, unsigned, unsigned long long, unsigned long long>> keys;
  for (const auto& u : used) {
    EXPECT_TRUE(keys.insert({u.actor_id, u.env_instance, u.incarnation, u.seq}).second)
        << "used twice";
    EXPECT_EQ(u.policy_version, static_cast<unsigned long long>(u.iteration - 1));  // lag 0
  }
}

// A learner whose batch waits publishes a heartbeat on the metrics topic, with every counter
// and the reason; when an actor's segments keep failing for their policy (it follows weights
// the learner does not have), it announces its weights again under a new learner session.
TEST(LearnerProcessTest, AWaitingLearnerSaysWhyOnTheMetricsTopicAndAnnouncesItsWeightsAgain) {
  const config::RunConfig c = SmallConfig();  // weights_wait_timeout_s 1
  TempDir dir("waiting");
  learner::Learner l(c.learn());
  LearnerProcessOptions o = OptionsFromConfig(c, dir.path());
  InMemoryChannel<dds::Segment> segments;
  InMemoryChannel<dds::PolicyWeights> weights;
  InMemoryChannel<dds::LearnerMetrics> metrics;
  LearnerIo io;
  io.segments = &segments;
  io.weights = &weights;
  io.metrics = &metrics;
  io.segments_invalid = [] { return uint64_t{7}; };
  for (uint64_t seq = 0; seq < 5; ++seq) {
    dds::Segment s = HandSegment(0, seq, 2);
    s.num_steps = 50;
    s.obs.assign(50 * dds::kObsDim, 0.1);
    s.actions.assign(50 * dds::kActDim, 0.0);
    s.log_probs.assign(50, -1.0);  // not what the policy gives
    s.rewards.assign(50, 0.0);
    s.step_flags.assign(50, 0);
    s.final_obs.clear();
    s.episode_returns.clear();
    s.episode_lengths.clear();
    s.episode_success.clear();
    ASSERT_TRUE(segments.Publish(s).ok());
  }
  std::atomic<bool> stop{false};
  (void)spdlog::default_logger_raw();
  Status result;
  std::thread learner([&] { result = RunLearner(l, o, io, stop); });
  std::vector<dds::LearnerMetrics> beats;
  std::vector<dds::PolicyWeights> announced;
  const bool seen = testing::WaitFor(
      [&] {
        (void)metrics.Take(&beats, 100, 0s);
        (void)weights.Take(&announced, 100, 0s);
        std::set<uint64_t> sessions;
        for (const dds::PolicyWeights& w : announced) sessions.insert(w.learner_session);
        return beats.size() >= 2 && sessions.size() >= 2;
      },
      testing::Scaled(30s));
  stop = true;
  learner.join();
  ASSERT_TRUE(seen) << beats.size() << " heartbeats, " << announced.size() << " weights";
  EXPECT_TRUE(result.ok()) << result.message();
  for (const dds::LearnerMetrics& b : beats) {
    EXPECT_EQ(b.wait_reason,
              "waiting for segments of policy version 0: 5 segments dropped (log-prob mismatch "
              "5), the last from actor 2; have 0/4");
    EXPECT_EQ(b.iteration, 0u);
    EXPECT_EQ(b.segments_logprob_mismatch, 5u);
    EXPECT_EQ(b.segments_invalid, 7u);
    EXPECT_EQ(b.segments_dropped, 12u);
    EXPECT_GT(b.wait_s, 0);
  }
  // Every announcement is of the current policy, version 0.
  for (const dds::PolicyWeights& w : announced) EXPECT_EQ(w.version, 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "metrics.csv") &&
               !testing::ReadCsv(dir / "metrics.csv").empty());  // heartbeats are no rows
}

// truav-monitor's table shows every reject counter of the learner and of each actor, and a stall
// line: the learner's reason while it waits, or how long its metrics have not come.
TEST(MonitorTest, TableShowsTheRejectCountersAndWhyTheLearnerWaits) {
  monitor::MonitorView view(7, "run", 10);
  const auto t0 = std::chrono::steady_clock::time_point{} + 1h;
  dds::LearnerMetrics m;
  m.iteration = 12;
  m.segments_used = 48;
  m.segments_invalid = 1;
  m.segments_stale = 2;
  m.segments_ahead = 3;
  m.segments_duplicate = 4;
  m.segments_seq_jump = 5;
  m.segments_wrong_shape = 6;
  m.segments_logprob_mismatch = 64;
  m.segments_dropped = 85;
  m.status_invalid = 8;
  m.wait_reason = "waiting for segments of policy version 12: 64 segments dropped";
  m.wait_s = 30;
  view.OnMetrics(m, t0);
  dds::ActorStatus a;
  a.actor_id = 0;
  a.weights_invalid = 1;
  a.weights_undecodable = 500;
  a.weights_not_newer = 3;
  a.messages_rejected = 504;
  a.segments_failed = 9;
  view.OnStatus(a, t0);
  const std::string table = view.Table(t0 + 2s);
  for (const char* want :
       {"segments used 48, dropped 85: invalid 1, stale 2, ahead 3, duplicate 4, seq jump 5, "
        "wrong length 6, log-prob mismatch 64; status invalid 8",
        "STALLED for 32 s: waiting for segments of policy version 12: 64 segments dropped",
        "actor 0 refused weights: 1 invalid, 500 undecodable, 3 not newer", "rejected  failed",
        "       504       9"}) {
    EXPECT_NE(table.find(want), std::string::npos) << want << " not in\n" << table;
  }
  // An iteration's sample: no stall line, until the metrics stop coming.
  m.wait_reason.clear();
  m.wait_s = 0;
  view.OnMetrics(m, t0);
  EXPECT_EQ(view.Table(t0 + 2s).find("STALLED"), std::string::npos) << view.Table(t0 + 2s);
  EXPECT_NE(view.Table(t0 + 40s).find("STALLED? no metrics for 40 s"), std::string::npos)
      << view.Table(t0 + 40s);
}

// metrics.csv's training_time_s is the run's learner time over every process: a new learner's
// is its own wall time; a resumed one continues from the total its checkpoint holds.
TEST(LearnerProcessTest, ResumedLearnerContinuesTheTrainingTime) {
  const config::RunConfig c = SmallConfig();
  TempDir dir("training_time");
  {
    LoopRig rig(c);
    learner::Learner l(c.learn());
    ASSERT_TRUE(rig.RunLearner(l, dir.path(), 2).ok());
  }
  const auto first = testing::ReadCsv(dir / "metrics.csv");
  ASSERT_EQ(first.size(), 2u);
  for (const auto& r : first) EXPECT_EQ(r.at("training_time_s"), r.at("wall_time_s"));
  StatusOr<learner::Learner> saved = learner::LoadLearner(CheckpointPath(dir.path()));
  ASSERT_TRUE(saved.ok()) << saved.message();
  // The final checkpoint is saved after the last row: its total is at least that row's.
  EXPECT_GE(saved.value().training_time_s(), std::stod(first[1].at("wall_time_s")));
  EXPECT_LT(saved.value().training_time_s(), std::stod(first[1].at("wall_time_s")) + 60);

  // Earlier processes of this run took 1000.25 s in all (as if it had been resumed before).
  constexpr double kEarlier = 1000.25;
  learner::Learner edited = saved.value();
  edited.set_training_time_s(kEarlier);
  ASSERT_TRUE(learner::SaveLearner(edited, CheckpointPath(dir.path())).ok());
  StatusOr<learner::Learner> resumed = OpenLearner(c, dir.path(), true);
  ASSERT_TRUE(resumed.ok()) << resumed.message();
  EXPECT_EQ(resumed.value().training_time_s(), kEarlier);
  {
    LoopRig rig(c);
    ASSERT_TRUE(rig.RunLearner(resumed.value(), dir.path(), 4).ok());
  }
  const auto rows = testing::ReadCsv(dir / "metrics.csv");
  ASSERT_EQ(rows.size(), 4u);
  double previous = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const double wall = std::stod(rows[i].at("wall_time_s"));
    const double total = std::stod(rows[i].at("training_time_s"));
    EXPECT_NEAR(total, (i < 2 ? 0 : kEarlier) + wall, 1e-5) << "row " << i;
    EXPECT_GT(total, previous) << "row " << i;  // never restarts
    previous = total;
  }
  StatusOr<learner::Learner> final_state = learner::LoadLearner(CheckpointPath(dir.path()));
  ASSERT_TRUE(final_state.ok());
  EXPECT_GE(final_state.value().training_time_s(), previous);
  EXPECT_EQ(final_state.value().training_time_s(), resumed.value().training_time_s());
}

// --init-from: a new run's learner starts from a trained one's checkpoint (its policy, at
// iteration 0); it cannot be combined with --resume, and a file that is not a learner checkpoint
// is refused with its name.
TEST(LearnerProcessTest, InitFromWarmStartsANewRunAndIsRefusedWithResume) {
  const config::RunConfig c = SmallConfig();
  TempDir first("warm_from"), second("warm_to");
  {
    LoopRig rig(c);
    learner::Learner l(c.learn());
    ASSERT_TRUE(rig.RunLearner(l, first.path(), 2).ok());
  }
  const std::string from = CheckpointPath(first.path());
  StatusOr<learner::Learner> trained = learner::LoadLearner(from);
  ASSERT_TRUE(trained.ok()) << trained.message();
  StatusOr<learner::Learner> warm = OpenLearner(c, second.path(), false, from);
  ASSERT_TRUE(warm.ok()) << warm.message();
  EXPECT_EQ(warm.value().iteration(), 0);
  EXPECT_EQ(warm.value().params(), trained.value().params());
  EXPECT_EQ(warm.value().training_time_s(), trained.value().training_time_s());
  {
    LoopRig rig(c);
    ASSERT_TRUE(rig.RunLearner(warm.value(), second.path(), 1).ok());
  }
  EXPECT_EQ(warm.value().iteration(), 1);
  // With --resume, refused before anything is read.
  StatusOr<learner::Learner> both = OpenLearner(c, second.path(), true, from);
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.message().find("--init-from"), std::string::npos) << both.message();
  // Not a checkpoint: refused naming the file.
  TempDir third("warm_bad");
  const std::string bad = third / "not_a_checkpoint.bin";
  std::ofstream(bad) << "not a checkpoint";
  StatusOr<learner::Learner> refused = OpenLearner(c, third.path(), false, bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find(bad), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("--init-from"), std::string::npos) << refused.message();
}

// A metrics.csv written by a learner with other columns is refused, not appended to with rows of
// another width, and left as it was.
TEST(LearnerProcessTest, MetricsCsvWithAnotherHeaderIsRefusedAndLeftUntouched) {
  TempDir dir("old_metrics");
  const std::string path = dir / "metrics.csv";
  const std::string old = "iteration,env_steps,wall_time_s\n1,200,0.5\n2,400,1.0\n";
  std::ofstream(path) << old;
  StatusOr<MetricsCsv> csv = MetricsCsv::Open(path, 1);
  ASSERT_FALSE(csv.ok());
  EXPECT_NE(csv.message().find(path + ": its header is not this learner's"), std::string::npos)
      << csv.message();
  EXPECT_EQ(testing::ReadText(path), old);
}

// survival_rate was named success_rate in metrics.csv before: such a file is resumed, its header
// renamed and its rows kept (those past the checkpoint dropped as always).
TEST(LearnerProcessTest, MetricsCsvWithTheOldNameOfSurvivalRateIsRenamed) {
  TempDir dir("renamed_metrics");
  const std::string path = dir / "metrics.csv";
  const std::string old_header = MetricsCsv::HeaderBeforeSurvivalRate();
  ASSERT_NE(old_header.find(",success_rate,"), std::string::npos);
  ASSERT_EQ(old_header.find("survival_rate"), std::string::npos);
  std::ofstream(path) << old_header << "\n1,a\n2,b\n";
  StatusOr<MetricsCsv> csv = MetricsCsv::Open(path, 1);
  ASSERT_TRUE(csv.ok()) << csv.message();
  EXPECT_EQ(testing::ReadText(path), MetricsCsv::Header() + "\n1,a\n");
  EXPECT_NE(MetricsCsv::Header().find(",survival_rate,"), std::string::npos);
}

TEST(ActorTest, TrainingEpisodesLastDistTrainEpisodeSteps) {
  config::RunConfig c = SmallConfig();
  c.mutable_dist()->set_train_episode_steps(0);  // 0: the task's own episodes
  EXPECT_EQ(sim::MakeTrainingParams(c).step_limit, c.sim().episode().max_steps());
  // A level start at about hover thrust survives; its episode is truncated at step 30.
  c.mutable_dist()->set_train_episode_steps(30);
  EXPECT_EQ(sim::MakeTrainingParams(c).step_limit, 30);
  sim::BatchEnv::Options o;
  o.num_envs = 1;
  o.seed = 5;
  o.initial = sim::InitialMode::kLevel;
  sim::BatchEnv env(sim::MakeTrainingParams(c), o);
  env.ResetAll();
  std::vector<double> a(sim::kActDim, 0.67);  // about hover thrust
  sim::StepResult r;
  int first_end = -1;
  bool truncated = false;
  for (int t = 1; t <= 40 && first_end < 0; ++t) {
    env.Step(a.data(), &r);
    if (r.truncated[0] || r.terminated[0]) {
      first_end = t;
      truncated = r.truncated[0];
    }
  }
  EXPECT_EQ(first_end, 30);
  EXPECT_TRUE(truncated);
}

TEST(LearnerProcessTest, KeepsThePolicyOfEveryKthIteration) {
  config::RunConfig c = SmallConfig();
  c.mutable_dist()->set_keep_policy_every_iterations(2);
  TempDir dir("snapshots");
  LoopRig rig(c);
  learner::Learner l(c.learn());
  ASSERT_TRUE(rig.RunLearner(l, dir.path(), 5).ok());
  for (int it = 1; it <= 5; ++it) {
    EXPECT_EQ(std::filesystem::exists(PolicySnapshotPath(dir.path(), it)), it % 2 == 0) << it;
  }
  EXPECT_EQ(PolicySnapshotPath(dir.path(), 4),
            (std::filesystem::path(dir.path()) / "policies" / "policy-0000004.bin").string());
  StatusOr<policy::Policy> p2 = policy::LoadPolicy(PolicySnapshotPath(dir.path(), 2));
  StatusOr<policy::Policy> p4 = policy::LoadPolicy(PolicySnapshotPath(dir.path(), 4));
  ASSERT_TRUE(p2.ok()) << p2.message();
  ASSERT_TRUE(p4.ok()) << p4.message();
  EXPECT_NE(p2.value().ToProto().SerializeAsString(), p4.value().ToProto().SerializeAsString());
  // Iteration 5 changed the policy again; the snapshot of 4 is not the final one.
  EXPECT_NE(p4.value().ToProto().SerializeAsString(), l.policy().ToProto().SerializeAsString());
  StatusOr<learner::Learner> final_state = learner::LoadLearner(CheckpointPath(dir.path()));
  ASSERT_TRUE(final_state.ok());
  EXPECT_EQ(final_state.value().policy().ToProto().SerializeAsString(),
            l.policy().ToProto().SerializeAsString());
}

TEST(LearnerProcessTest, CorruptCheckpointIsRefusedAndLeftUntouched) {
  const config::RunConfig c = SmallConfig();
  TempDir dir("corrupt");
  const std::string path = CheckpointPath(dir.path());
  ASSERT_TRUE(learner::SaveLearner(learner::Learner(c.learn()), path).ok());
  std::string bytes = testing::ReadText(path);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  StatusOr<learner::Learner> l = OpenLearner(c, dir.path(), true);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("checkpoint left untouched"), std::string::npos) << l.message();
  EXPECT_EQ(testing::ReadText(path), bytes);
  EXPECT_FALSE(OpenLearner(c, (dir / "empty"), true).ok());  // --resume without a checkpoint
}

// One learner writes a run directory: a second is refused and told which pid holds it; the lock
// goes with its holder.
TEST(LearnerProcessTest, RunDirectoryIsLockedByOneLearner) {
  TempDir dir("lock");
  StatusOr<RunDirLock> first = RunDirLock::Acquire(dir.path());
  ASSERT_TRUE(first.ok()) << first.message();
  {
    StatusOr<RunDirLock> second = RunDirLock::Acquire(dir.path());
    ASSERT_FALSE(second.ok());
    EXPECT_NE(second.message().find("in use by another learner (pid " + std::to_string(getpid())),
              std::string::npos)
        << second.message();
  }
  { RunDirLock released = std::move(first.value()); }
  EXPECT_TRUE(RunDirLock::Acquire(dir.path()).ok());
}

// What a process's flags can get wrong, named: the log level, the domain, the run dir.
TEST(DistProcessHelpers, BadLogLevelDomainAndRunDirAreRefusedNamingThem) {
  const spdlog::level::level_enum saved = spdlog::get_level();
  Status s = proc::SetLogLevel("loud");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--log-level: unknown level 'loud'"), std::string::npos)
      << s.message();
  EXPECT_TRUE(proc::SetLogLevel("off").ok());
  spdlog::set_level(saved);
  const config::DistConfig d = SmallConfig().dist();
  for (int bad : {-1, 233}) {
    StatusOr<proc::RunIdentity> r = proc::ResolveRun(d, bad, std::nullopt);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("--domain: must be in [0, 232] (got " + std::to_string(bad)),
              std::string::npos)
        << r.message();
  }
  EXPECT_TRUE(proc::ResolveRun(d, 232, std::nullopt).ok());
  StatusOr<RunDirLock> lock = RunDirLock::Acquire("/nonexistent/run");
  ASSERT_FALSE(lock.ok());
  EXPECT_NE(lock.message().find("/nonexistent/run/learner.lock: cannot open"), std::string::npos)
      << lock.message();
}

TEST(DistConfigTest, DerivedRunTagsAreValidAndDifferEveryTime) {
  const std::string a = proc::DeriveRunTag("runs/default-20261216-170000/");
  const std::string b = proc::DeriveRunTag("runs/default-20261216-170000");
  EXPECT_EQ(a.rfind("default_20261216_170000_", 0), 0u) << a;
  EXPECT_EQ(a.size(), std::string("default_20261216_170000_").size() + 12) << a;
  EXPECT_NE(a, b);
  EXPECT_TRUE(dds::CheckRunTag(a).ok()) << a;
  const std::string long_name = proc::DeriveRunTag("/tmp/" + std::string(200, 'x') + ".run");
  EXPECT_TRUE(dds::CheckRunTag(long_name).ok()) << long_name;
  EXPECT_TRUE(dds::CheckRunTag(proc::DeriveRunTag("")).ok());
}

TEST(DistConfigTest, RulesRefuseBadValues) {
  const std::string base = std::string("base: \"") + TRUAV_DIST_TEST_CONFIG + "\"\n";
  TempDir dir("rules");
  auto load = [&](const std::string& extra) {
    const std::string p = dir / "c.pbtxt";
    std::ofstream(p, std::ios::trunc) << base << extra;
    return config::LoadRunConfig(p, {"sim", "learn", "dist"});
  };
  EXPECT_TRUE(load("").ok()) << load("").message();
  StatusOr<config::RunConfig> r =
      load("dist { max_iterations: 0 max_env_steps: 0 max_wall_time_s: 0 }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("at least one of"), std::string::npos) << r.message();
  r = load("dist { run_tag: \"bad tag\" }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.run_tag"), std::string::npos) << r.message();
  r = load("dist { envs_per_actor: 0 }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.envs_per_actor"), std::string::npos) << r.message();
  r = load("dist { domain_id: 300 }");
  EXPECT_FALSE(r.ok());
  r = load("dist { keep_policy_every_iterations: -1 }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.keep_policy_every_iterations"), std::string::npos)
      << r.message();
  // The criterion's validation set must not be truav-eval's default test set.
  r = load("dist { stop_at_criterion { seed: 0 } }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.stop_at_criterion.seed"), std::string::npos) << r.message();
  EXPECT_TRUE(load("dist { stop_at_criterion { seed: 1 } }").ok());
  r = load("dist { stop_at_criterion { min_success_rate: 1.01 } }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.stop_at_criterion.min_success_rate"), std::string::npos);
  EXPECT_TRUE(load("dist { stop_at_criterion { min_success_rate: 1 } }").ok());
  r = load("dist { stop_at_criterion { min_mean_speed_m_s: 12 max_mean_speed_m_s: 11 } }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.stop_at_criterion.max_mean_speed_m_s"), std::string::npos);
  r = load("dist { stop_at_criterion { episodes: 0 } }");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("dist.stop_at_criterion.episodes"), std::string::npos);
}

// A loose criterion (any success rate, any angle and speed) is met at the first check: the run
// stops there, before its iteration limit, and keeps that policy.
TEST(LearnerProcessTest, StopsWhenThePolicyMeetsTheCriterion) {
  config::RunConfig c = SmallConfig();
  config::StopAtCriterion& k = *c.mutable_dist()->mutable_stop_at_criterion();
  k.set_every_iterations(2);
  k.set_episodes(8);
  k.set_min_success_rate(0);
  k.set_max_mean_abs_angle_deg(1e9);
  k.set_min_mean_speed_m_s(-1e9);
  k.set_max_mean_speed_m_s(1e9);
  TempDir dir("criterion_met");
  LoopRig rig(c);
  learner::Learner l(c.learn());
  ASSERT_TRUE(rig.RunLearner(l, dir.path(), 6).ok());
  EXPECT_EQ(l.iteration(), 2);
  const std::string json = testing::ReadText(dir / "criterion.json");
  EXPECT_NE(json.find("\"met\": true,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"iteration\": 2,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"episodes\": 8,"), std::string::npos) << json;
  StatusOr<policy::Policy> kept = policy::LoadPolicy(dir / "policy.bin");
  ASSERT_TRUE(kept.ok()) << kept.message();
  EXPECT_EQ(kept.value().ToProto().SerializeAsString(), l.policy().ToProto().SerializeAsString());
  const auto rows = testing::ReadCsv(dir / "validation.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("iteration"), "2");
  EXPECT_EQ(rows[0].at("met"), "1");
  EXPECT_EQ(rows[0].at("episodes"), "8");
}

// A criterion an untrained policy cannot meet: the run goes on to its iteration limit and
// criterion.json says so. The first check completes (there is no best yet) and its policy is
// kept as policy.bin, the best validated one; a later check gives up once it cannot beat it
// (a tie does not), and leaves policy.bin alone, in this process and in a resumed one.
TEST(LearnerProcessTest, ChecksEveryKIterationsAndKeepsTheBestValidatedPolicy) {
  config::RunConfig c = SmallConfig();
  config::StopAtCriterion& k = *c.mutable_dist()->mutable_stop_at_criterion();
  k.set_every_iterations(2);
  k.set_episodes(50);
  k.set_min_success_rate(0.9);  // at most 5 failures
  c.mutable_dist()->set_keep_policy_every_iterations(2);
  TempDir dir("criterion_not_met");
  LoopRig rig(c);
  learner::Learner l(c.learn());
  ASSERT_TRUE(rig.RunLearner(l, dir.path(), 5).ok());
  EXPECT_EQ(l.iteration(), 5);
  const std::string json = testing::ReadText(dir / "criterion.json");  // the last check
  EXPECT_NE(json.find("\"met\": false,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"iteration\": 4,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"best\": {\"iteration\": 2,"), std::string::npos) << json;
  auto rows = testing::ReadCsv(dir / "validation.csv");
  ASSERT_EQ(rows.size(), 2u);  // iterations 2 and 4
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("met"), "0");
    EXPECT_EQ(row.at("success_rate"), "0.000000");  // an untrained policy fails every start
  }
  EXPECT_EQ(rows[0].at("gave_up_early"), "0");
  EXPECT_EQ(rows[0].at("episodes"), "50");
  const std::string kept = testing::ReadText(dir / "policy.bin");
  EXPECT_EQ(kept, testing::ReadText(PolicySnapshotPath(dir.path(), 2)));
  EXPECT_NE(kept, testing::ReadText(PolicySnapshotPath(dir.path(), 4)));

  // A resumed learner reads the best from validation.csv: its checks (6, 8) cannot beat it.
  StatusOr<learner::Learner> resumed = OpenLearner(c, dir.path(), true);
  ASSERT_TRUE(resumed.ok()) << resumed.message();
  LoopRig rig2(c, 1000);  // a new actor process: fresh environments, a new incarnation
  ASSERT_TRUE(rig2.RunLearner(resumed.value(), dir.path(), 8).ok());
  rows = testing::ReadCsv(dir / "validation.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(testing::ReadText(dir / "policy.bin"), kept);
  EXPECT_NE(testing::ReadText(dir / "criterion.json").find("\"best\": {\"iteration\": 2,"),
            std::string::npos);
}

// The check gives up at the failure that rules the criterion out, or, given a best to beat, at
// the failure that also ties that best; without one it runs every episode.
TEST(CriterionCheckTest, GivesUpOnlyWhenItCanNeitherMeetTheCriterionNorBeatTheBest) {
  config::RunConfig c = SmallConfig();
  config::StopAtCriterion k = c.dist().stop_at_criterion();
  k.set_episodes(40);
  k.set_seed(5);
  k.set_min_success_rate(0.9);  // at most 4 failures
  k.set_stop_success_rate(0);   // no margin of the stop's own
  learner::CriterionCheck check(sim::MakeParams(c.sim()), k);
  learner::Learner l(c.learn());  // untrained: fails every start
  const learner::CriterionResult plain = check.Check(l.policy());
  EXPECT_TRUE(plain.gave_up_early);
  EXPECT_EQ(plain.episodes, 5);
  EXPECT_EQ(plain.failures, 5);
  const learner::CriterionResult beat = check.Check(l.policy(), 12);
  EXPECT_TRUE(beat.gave_up_early);
  EXPECT_EQ(beat.episodes, 12);
  const learner::CriterionResult full = check.Check(l.policy(), std::numeric_limits<int>::max());
  EXPECT_FALSE(full.gave_up_early);
  EXPECT_EQ(full.episodes, 40);
  EXPECT_EQ(full.failures, 40);
  EXPECT_EQ(full.success_rate, 0);
  // The stop's own bar, above the criterion's: at most 2 failures, so the check gives up at the
  // third; a stop bar below the criterion's changes nothing.
  k.set_stop_success_rate(0.95);
  const learner::CriterionResult stricter =
      learner::CriterionCheck(sim::MakeParams(c.sim()), k).Check(l.policy());
  EXPECT_TRUE(stricter.gave_up_early);
  EXPECT_EQ(stricter.episodes, 3);
  EXPECT_EQ(learner::CriterionCheck(sim::MakeParams(c.sim()), k).criterion().min_success_rate(),
            0.9);
  k.set_stop_success_rate(0.5);
  EXPECT_EQ(learner::CriterionCheck(sim::MakeParams(c.sim()), k).Check(l.policy()).episodes, 5);
}

}  // namespace
}  // namespace truav::learner
