// Single bad messages against a running, unsecured run (truav-learner and truav-actor as built,
// real DDS on loopback), written by this test process as any client of the domain could: forged
// weights of each kind, a segment that would mute a real stream, floods of undecodable weights and
// of replays of the current sample. After each, the run makes at least 10 more iterations within a
// minute. A stalled learner says why on the metrics topic, in its log and in truav-monitor's
// table. Domains 75-77; one test at a time (RESOURCE_LOCK, tests/dist/CMakeLists.txt); every
// time bound is multiplied by TRUAV_TIME_SCALE.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <random>
#include <thread>

#include "common/dds/dds.h"
#include "common/policy/policy_file.h"
#include "dist_test_util.h"

namespace truav::learner {
namespace {

using namespace std::chrono_literals;
using testing::ReadCsv;
using testing::ReadText;
using testing::Scaled;
using testing::TempDir;
using testing::WaitFor;

std::shared_ptr<dds::Participant> Join(uint32_t domain, const std::string& tag) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.run_tag = tag;
  o.config = "file://" + dds::DefaultLocalConfigPath();
  auto p = dds::Participant::Create(o);
  EXPECT_TRUE(p.ok()) << p.message();
  return p.ok() ? p.value() : nullptr;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A learner and one actor of tests/dist/small.pbtxt (4 segments of 50 steps per iteration, weights
// wait 1 s), and this process as a participant of their domain. The learning rate stays constant:
// this run makes hundreds of iterations a second, and an annealed rate would reach 0 within
// seconds, after which a forged copy of the current policy under the next version would be the
// learner's own next policy and cost nothing.
class LiveRun {
 public:
  LiveRun(int domain, const std::string& name, bool with_actor = true)
      : domain_(domain), tag_(name + "_" + std::to_string(getpid())), dir_(name) {
    const std::string config = testing::WriteConfig(
        dir_, "learn { anneal_learning_rate: false }\ndist { max_iterations: 1000000 }");
    EXPECT_TRUE(sup_.Start({"learner", testing::Learner(config, dir_.path(), domain, tag_),
                            dir_ / "learner.log", false})
                    .ok());
    if (with_actor) {
      EXPECT_TRUE(
          sup_.Start({"actor", testing::Actor(config, 0, domain, tag_), dir_ / "actor.log", false})
              .ok());
    }
    p_ = Join(domain, tag_);
  }
  ~LiveRun() {
    for (const char* name : {"learner", "actor", "monitor"}) (void)testing::Terminate(sup_, name);
  }

  size_t Rows() const { return ReadCsv(dir_ / "metrics.csv").size(); }
  // True when the run makes `n` more iterations within a minute (scaled) after `fault`; prints
  // how long they took (docs/security.md quotes these).
  bool Advances(size_t n, const std::string& fault) {
    const size_t from = Rows();
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = WaitFor([&] { return Rows() >= from + n; }, Scaled(60s));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("after %s: %zu iterations in %.1f s\n", fault.c_str(), Rows() - from, s);
    if (!ok) ADD_FAILURE() << Rows() - from << " iterations in a minute; learner log:\n" << Log();
    return ok;
  }
  std::string Log() const { return ReadText(dir_ / "learner.log"); }
  std::string ActorLog() const { return ReadText(dir_ / "actor.log"); }

  // The learner's current weights sample (a reader joining now gets it at once).
  dds::PolicyWeights CurrentWeights() {
    auto sub = dds::WeightsSubscriber::Create(p_);
    EXPECT_TRUE(sub.ok()) << sub.message();
    std::vector<dds::PolicyWeights> got;
    EXPECT_TRUE(WaitFor([&] { return sub.value()->Take(&got, 16, 100ms).ok() && !got.empty(); },
                        Scaled(20s)));
    return got.empty() ? dds::PolicyWeights{} : got.back();
  }
  // Writes one weights sample through a writer of its own, gone once the actor acknowledged it.
  void PublishWeights(const dds::PolicyWeights& w) {
    auto pub = dds::WeightsPublisher::Create(p_);
    ASSERT_TRUE(pub.ok()) << pub.message();
    ASSERT_TRUE(pub.value()->WaitForSubscribers(1, Scaled(20s)).ok());
    ASSERT_TRUE(pub.value()->Publish(w).ok());
    ASSERT_TRUE(pub.value()->WaitForAcknowledgements(Scaled(10s)).ok());
  }
  // Writes `n` copies of the C sample of w as fast as a keep-all writer takes them.
  void FloodWeights(const dds::PolicyWeights& w, int n) {
    const dds_entity_t topic =
        dds_create_topic(p_->handle(), dds::Wire<dds::PolicyWeights>::Descriptor(),
                         p_->topic_name(dds::TopicKind::kWeights).c_str(), nullptr, nullptr);
    ASSERT_GT(topic, 0);
    dds_qos_t* qos = dds::MakeQos(dds::TopicKind::kWeights, true, {}, {});
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    const dds_entity_t writer = dds_create_writer(p_->handle(), topic, qos, nullptr);
    dds_delete_qos(qos);
    ASSERT_GT(writer, 0);
    ASSERT_TRUE(WaitFor(
        [&] {
          dds_publication_matched_status_t st;
          return dds_get_publication_matched_status(writer, &st) == 0 && st.current_count > 0;
        },
        Scaled(20s)));
    truav_msg_PolicyWeights c{};
    dds::Wire<dds::PolicyWeights>::ToWire(w, p_->run_tag(), 1, &c);
    for (int i = 0; i < n; ++i) ASSERT_EQ(dds_write(writer, &c), DDS_RETCODE_OK) << i;
    EXPECT_EQ(dds_wait_for_acks(writer, DDS_SECS(30)), DDS_RETCODE_OK);
    dds_delete(writer);
    dds_delete(topic);
  }
  // The latest status of actor 0 and metrics of the learner, waiting for pred to hold on them.
  bool WaitForStatus(const std::function<bool(const dds::ActorStatus&)>& pred) {
    auto sub = dds::ActorStatusSubscriber::Create(p_);
    EXPECT_TRUE(sub.ok()) << sub.message();
    std::vector<dds::ActorStatus> got;
    return WaitFor(
        [&] {
          got.clear();
          return sub.value()->Take(&got, 64, 100ms).ok() && !got.empty() && pred(got.back());
        },
        Scaled(30s));
  }
  dds::LearnerMetrics LatestMetrics() {
    auto sub = dds::MetricsSubscriber::Create(p_);
    EXPECT_TRUE(sub.ok()) << sub.message();
    std::vector<dds::LearnerMetrics> got;
    EXPECT_TRUE(WaitFor([&] { return sub.value()->Take(&got, 16, 100ms).ok() && !got.empty(); },
                        Scaled(20s)));
    return got.empty() ? dds::LearnerMetrics{} : got.back();
  }

  proc::Supervisor& sup() { return sup_; }
  const TempDir& dir() const { return dir_; }
  const std::shared_ptr<dds::Participant>& participant() const { return p_; }
  int domain() const { return domain_; }
  const std::string& tag() const { return tag_; }

 private:
  int domain_;
  std::string tag_;
  TempDir dir_;
  proc::Supervisor sup_;
  std::shared_ptr<dds::Participant> p_;
};

// The policy bytes of w with the version inside them changed (a forgery that agrees with itself).
std::string Reversioned(const std::string& policy, uint64_t version) {
  StatusOr<policy::Policy> p = policy::DecodePolicy(policy, "the learner's weights");
  EXPECT_TRUE(p.ok()) << p.message();
  learn::PolicyState state = p.value().ToProto();
  state.set_version(version);
  return policy::EncodePolicy(policy::Policy::FromProto(state).value());
}

// Stops the learner process (SIGSTOP) while it lives, so that nothing newer than a forged
// sample reaches the actor meanwhile; SIGCONT on destruction.
class Frozen {
 public:
  explicit Frozen(pid_t pid) : pid_(pid) { EXPECT_EQ(::kill(pid_, SIGSTOP), 0); }
  ~Frozen() { ::kill(pid_, SIGCONT); }
  Frozen(const Frozen&) = delete;
  Frozen& operator=(const Frozen&) = delete;

 private:
  pid_t pid_;
};

// One forged PolicyWeights of each kind, each surely adopted (the learner is stopped until the
// actor has taken it, so no newer real sample competes): the observed session with the next
// version, or a version far ahead (the learner sees the actor's segments go unused and announces
// its weights again under a new session), and the learner's own bytes under a fresh session (the
// learner's next version wins).
TEST(WireFaultTest, OneForgedWeightsSampleOfEachKindCostsTheRunSecondsOnly) {
  LiveRun run(75, "forged");
  ASSERT_TRUE(WaitFor([&] { return run.Rows() >= 3; }, Scaled(60s))) << run.Log();
  std::mt19937_64 rng(std::random_device{}());
  // What the learner published last, as a reader that has been listening all along saw it (a
  // stopped learner cannot serve a new reader its latest sample).
  auto wsub = dds::WeightsSubscriber::Create(run.participant());
  ASSERT_TRUE(wsub.ok()) << wsub.message();
  dds::PolicyWeights last;
  auto latest = [&] {
    std::vector<dds::PolicyWeights> got;
    std::this_thread::sleep_for(300ms);  // anything in flight arrives
    // At most 2 s: a running learner of this small config publishes faster than the reader
    // drains, and would keep the loop going for as long as it runs.
    const auto until = std::chrono::steady_clock::now() + 2s;
    while (std::chrono::steady_clock::now() < until && wsub.value()->Take(&got, 16, 100ms).ok() &&
           !got.empty()) {
      last = got.back();
      got.clear();
    }
    return last;
  };
  ASSERT_TRUE(WaitFor([&] { return !latest().policy.empty(); }, Scaled(20s)));
  for (uint64_t ahead : {uint64_t{1}, uint64_t{1000}}) {
    const size_t announced = Count(run.Log(), "again under a new learner session");
    {
      Frozen frozen(run.sup().pid("learner"));
      dds::PolicyWeights w = latest();
      w.version += ahead;
      w.iteration = w.version;
      w.policy = Reversioned(w.policy, w.version);
      w.checksum = 0;
      w.timestamp_ns = 0;
      run.PublishWeights(w);
      ASSERT_TRUE(run.WaitForStatus([&](const dds::ActorStatus& s) {
        return s.policy_version == w.version;
      })) << "the actor did not adopt the forged version "
          << w.version;
    }
    ASSERT_TRUE(
        run.Advances(10, "forged weights, observed session, version +" + std::to_string(ahead)));
    EXPECT_GT(Count(run.Log(), "again under a new learner session"), announced) << run.Log();
  }
  const size_t sessions = Count(run.ActorLog(), "another learner session");
  {
    Frozen frozen(run.sup().pid("learner"));
    dds::PolicyWeights w = latest();
    w.learner_session = rng() | 1;
    run.PublishWeights(w);
    ASSERT_TRUE(WaitFor([&] { return Count(run.ActorLog(), "another learner session") > sessions; },
                        Scaled(20s)))
        << "the actor did not adopt the fresh session:\n"
        << run.ActorLog();
  }
  const size_t announced = Count(run.Log(), "again under a new learner session");
  ASSERT_TRUE(run.Advances(10, "the learner's weights under a fresh session"));
  // Left for the learner's own session at its next version, with no announcement needed.
  EXPECT_GE(Count(run.ActorLog(), "another learner session"), sessions + 2) << run.ActorLog();
  EXPECT_EQ(Count(run.Log(), "again under a new learner session"), announced) << run.Log();
  EXPECT_EQ(testing::Terminate(run.sup(), "learner"), 0);
}

// A segment with a real stream's key and seq + MAX_SEQ_STEP, for every stream of the actor, is
// dropped without moving the streams' marks; floods of weights that pass the wire checks but do
// not decode, and of exact replays of the current sample, leave the real sample to the actor and
// buy no pile of stale segments.
TEST(WireFaultTest, MutingSegmentsAndWeightsFloodsCostTheRunSecondsOnly) {
  LiveRun run(76, "floods");
  ASSERT_TRUE(WaitFor([&] { return run.Rows() >= 3; }, Scaled(60s))) << run.Log();
  {
    // One real segment of each of the actor's 4 instances, seen as any reader of the topic sees
    // them, sent again with seq + 1024 and log_probs that are not the policy's.
    std::map<uint32_t, dds::Segment> real;
    {
      auto sub = dds::SegmentSubscriber::Create(run.participant());
      ASSERT_TRUE(sub.ok()) << sub.message();
      std::vector<dds::Segment> got;
      ASSERT_TRUE(WaitFor(
          [&] {
            got.clear();
            (void)sub.value()->Take(&got, 64, 100ms);
            for (dds::Segment& s : got) real.emplace(s.env_instance, std::move(s));
            return real.size() >= 4;
          },
          Scaled(30s)));
    }
    auto pub = dds::SegmentPublisher::Create(run.participant());
    ASSERT_TRUE(pub.ok()) << pub.message();
    ASSERT_TRUE(pub.value()->WaitForSubscribers(1, Scaled(20s)).ok());
    const uint64_t dropped_before = run.LatestMetrics().segments_dropped;
    for (auto& [instance, s] : real) {
      s.seq += dds::kMaxSeqStep;
      s.log_probs[0] += 1;
      s.timestamp_ns = 0;
      ASSERT_TRUE(pub.value()->Publish(s).ok());
    }
    ASSERT_TRUE(pub.value()->WaitForAcknowledgements(Scaled(10s)).ok());
    ASSERT_TRUE(run.Advances(10, "4 muting segments"));
    EXPECT_GE(run.LatestMetrics().segments_dropped, dropped_before + 4);
  }
  {
    // Undecodable: a valid checksum over bytes that are no policy.
    dds::PolicyWeights w = run.CurrentWeights();
    w.version += 1;
    w.policy.assign(2000, 'x');
    w.checksum = 0;
    run.FloodWeights(w, 500);
    ASSERT_TRUE(run.Advances(10, "500 undecodable weights"));
    EXPECT_TRUE(run.WaitForStatus([](const dds::ActorStatus& s) {
      return s.weights_undecodable >= 500 && s.messages_rejected >= 500;
    }));
  }
  {
    // Exact replays of the current sample.
    const uint64_t stale_before = run.LatestMetrics().segments_stale;
    run.FloodWeights(run.CurrentWeights(), 2000);
    ASSERT_TRUE(run.Advances(10, "2000 replays of the current weights"));
    // Each replay could grant another rollout (4 segments); at most one grant per half weights
    // wait (0.5 s) does, and the flood lasts a few seconds at most.
    const uint64_t stale = run.LatestMetrics().segments_stale - stale_before;
    std::printf("the replays bought %llu stale segments\n", static_cast<unsigned long long>(stale));
    EXPECT_LE(stale, 100u) << "stale segments bought by the replays";
  }
  EXPECT_EQ(testing::Terminate(run.sup(), "learner"), 0);
}

// A learner whose batch cannot complete (its only segments come from an "actor" whose log_probs
// are not the policy's) publishes its metrics every few seconds with every counter and the reason,
// logs the reason as a warning once, and truav-monitor's table shows the counters and a stall line.
TEST(WireFaultTest, AStalledLearnerSaysWhyOnTheMetricsTopicInItsLogAndInTheMonitor) {
  LiveRun run(77, "stalled", /*with_actor=*/false);
  ASSERT_TRUE(run.sup()
                  .Start({"monitor",
                          {TRUAV_MONITOR_BIN, "--domain", std::to_string(run.domain()), "--tag",
                           run.tag(), "--refresh-s", "0.5"},
                          run.dir() / "monitor.txt",
                          false})
                  .ok());
  auto metrics = dds::MetricsSubscriber::Create(run.participant());
  ASSERT_TRUE(metrics.ok()) << metrics.message();
  auto pub = dds::SegmentPublisher::Create(run.participant());
  ASSERT_TRUE(pub.ok()) << pub.message();
  ASSERT_TRUE(pub.value()->WaitForSubscribers(1, Scaled(20s)).ok());
  for (uint64_t seq = 0; seq < 64; ++seq) {
    dds::Segment s;
    s.actor_id = 9;
    s.incarnation = 9;
    s.seq = seq;
    s.num_steps = 50;
    s.obs.assign(50 * dds::kObsDim, 0.1);
    s.actions.assign(50 * dds::kActDim, 0.0);
    s.log_probs.assign(50, -1.0);  // not what the policy gives
    s.rewards.assign(50, 0.1);
    s.step_flags.assign(50, 0);
    s.next_obs.assign(dds::kObsDim, 0.0);
    ASSERT_TRUE(pub.value()->Publish(s).ok());
  }
  ASSERT_TRUE(pub.value()->WaitForAcknowledgements(Scaled(10s)).ok());
  const std::string reason =
      "waiting for segments of policy version 0: 64 segments dropped (log-prob mismatch 64), the "
      "last from actor 9; have 0/4";
  // Heartbeats: three samples with the reason and the counters, a second or more apart.
  std::vector<dds::LearnerMetrics> beats;
  ASSERT_TRUE(WaitFor(
      [&] {
        std::vector<dds::LearnerMetrics> got;
        (void)metrics.value()->Take(&got, 16, 100ms);
        for (const dds::LearnerMetrics& m : got) {
          if (m.wait_reason == reason) beats.push_back(m);
        }
        return beats.size() >= 3;
      },
      Scaled(30s)))
      << beats.size() << " heartbeats; learner log:\n"
      << run.Log();
  for (const dds::LearnerMetrics& m : beats) {
    EXPECT_EQ(m.iteration, 0u);
    EXPECT_EQ(m.segments_logprob_mismatch, 64u);
    EXPECT_EQ(m.segments_dropped, 64u);
    EXPECT_GT(m.wait_s, 0);
  }
  EXPECT_GT(beats.back().wait_s, beats.front().wait_s);
  // The monitor's table: the counters and the stall line.
  ASSERT_TRUE(WaitFor(
      [&] {
        const std::string table = ReadText(run.dir() / "monitor.txt");
        return table.find("log-prob mismatch 64") != std::string::npos &&
               table.find("STALLED for") != std::string::npos &&
               table.find(reason) != std::string::npos;
      },
      Scaled(20s)))
      << ReadText(run.dir() / "monitor.txt");
  // One warning per stall, however long it lasts (the stall is 3+ report periods old by now).
  const std::string log = run.Log();
  EXPECT_EQ(Count(log, "[warning] " + reason), 1u) << log;
  EXPECT_GE(Count(log, "[info] " + reason), 1u) << log;
  EXPECT_EQ(testing::Terminate(run.sup(), "learner"), 0);
}

}  // namespace
}  // namespace truav::learner
