// DDS Security for a run (truav-launch --secure, deploy/security/make_identities.sh): a secured
// run trains; a participant without the run's identity (none, or one from another CA) gets no
// data and its segments are not used; an actor's identity cannot publish weights; a missing
// security file is named. Domains 71-74; each test kills its processes on exit.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <set>

#include "common/dds/dds.h"
#include "common/policy/policy_file.h"
#include "dist_test_util.h"
#include "learner/checkpoint.h"

namespace truav::learner {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::ReadAudit;
using testing::ReadCsv;
using testing::TempDir;
using testing::WaitFor;

const std::string kBaseUri = "file://" + dds::DefaultLocalConfigPath();

// Runs make_identities.sh; its exit code (output in <dir>/make_identities.log).
int MakeIdentities(const TempDir& dir, const std::string& security_dir, int domain,
                   const std::string& tag, const std::vector<std::string>& names) {
  std::vector<std::string> argv{TRUAV_IDENTITY_SCRIPT, security_dir, std::to_string(domain), tag};
  argv.insert(argv.end(), names.begin(), names.end());
  proc::Supervisor sup;
  EXPECT_TRUE(sup.Start({"make", argv, dir / "make_identities.log", false}).ok());
  return testing::WaitExit(sup, "make", 60s);
}

// A participant of this test process with the given Cyclone configuration (several sources
// allowed, comma-separated).
StatusOr<std::shared_ptr<dds::Participant>> Join(uint32_t domain, const std::string& tag,
                                                 const std::string& config) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.run_tag = tag;
  o.config = config;
  return dds::Participant::Create(o);
}

std::vector<std::string> SecureLaunch(const std::string& config, const std::string& run, int domain,
                                      const std::string& tag) {
  return {TRUAV_LAUNCH_BIN,
          "--config",
          config,
          "--run-dir",
          run,
          "--actors",
          "1",
          "--domain",
          std::to_string(domain),
          "--tag",
          tag,
          "--secure",
          "--record-segments"};
}

// A segment that passes the wire validation of a learner of small.pbtxt for policy `version`,
// from an actor id no real actor has.
constexpr uint32_t kIntruderActor = 777;
dds::Segment IntruderSegment(uint64_t version, uint64_t seq) {
  constexpr uint32_t kSteps = 50;  // small.pbtxt steps_per_rollout
  dds::Segment s;
  s.incarnation = 777;
  s.actor_id = kIntruderActor;
  s.policy_version = version;
  s.seq = seq;
  s.num_steps = kSteps;
  s.obs.assign(kSteps * dds::kObsDim, 0.1);
  s.actions.assign(kSteps * dds::kActDim, 0.0);
  s.log_probs.assign(kSteps, -1.0);
  s.rewards.assign(kSteps, 100.0);
  s.step_flags.assign(kSteps, 0);
  s.next_obs.assign(dds::kObsDim, 0.0);
  return s;
}

// What an outsider on the run's domain achieved in `duration`: weights received, and the most
// learners its segment writer was ever matched with, while writing segments for every policy
// version up to 50.
struct IntrusionResult {
  size_t weights_received = 0;
  uint32_t segment_readers_matched = 0;
  uint64_t segments_written = 0;
};
IntrusionResult Intrude(const std::shared_ptr<dds::Participant>& p, std::chrono::seconds duration) {
  IntrusionResult r;
  auto weights = dds::WeightsSubscriber::Create(p);
  auto segments = dds::SegmentPublisher::Create(p);
  EXPECT_TRUE(weights.ok()) << weights.message();
  EXPECT_TRUE(segments.ok()) << segments.message();
  if (!weights.ok() || !segments.ok()) return r;
  const auto deadline = std::chrono::steady_clock::now() + duration;
  std::vector<dds::PolicyWeights> got;
  uint64_t seq = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    for (uint64_t version = 0; version <= 50; ++version) {
      if (segments.value()->Publish(IntruderSegment(version, seq++)).ok()) ++r.segments_written;
    }
    r.segment_readers_matched =
        std::max(r.segment_readers_matched, segments.value()->matched_subscribers());
    StatusOr<size_t> n = weights.value()->Take(&got, 8, 200ms);
    if (n.ok()) r.weights_received += n.value();
  }
  return r;
}

TEST(SecureRunTest, TrainsAndWritesALoadableCheckpoint) {
  const int domain = 71;
  const std::string tag = "s300_" + std::to_string(getpid());
  TempDir dir("secure_train");
  const std::string run = dir / "run";
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 4 }");
  proc::Supervisor sup;
  ASSERT_TRUE(
      sup.Start({"launch", SecureLaunch(config, run, domain, tag), dir / "launch.log", false})
          .ok());
  ASSERT_EQ(testing::WaitExit(sup, "launch", 90s), 0)
      << testing::ReadText(dir / "launch.log") << testing::ReadText(run + "/logs/actor-0.log");

  // Every process joined with its own identity; keys are private.
  for (const std::string name : {"learner", "actor-0", "monitor"}) {
    EXPECT_TRUE(fs::is_regular_file(run + "/security/" + name + ".xml")) << name;
    const auto perms = fs::status(run + "/security/identities/" + name + "_key.pem").permissions();
    EXPECT_EQ(perms & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write) << name;
  }
  EXPECT_NE(testing::ReadText(run + "/logs/learner.log").find("security/learner.xml"),
            std::string::npos);
  EXPECT_NE(testing::ReadText(run + "/logs/actor-0.log").find("security/actor-0.xml"),
            std::string::npos);
  const auto rows = ReadCsv(run + "/metrics.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(std::stoul(rows[i].at("iteration")), i + 1);
    EXPECT_EQ(std::stoul(rows[i].at("env_steps")), (i + 1) * 200);
  }
  StatusOr<learner::Learner> ck = learner::LoadLearner(run + "/checkpoint.bin");
  ASSERT_TRUE(ck.ok()) << ck.message();
  EXPECT_EQ(ck.value().iteration(), 4);
  const auto used = ReadAudit(run + "/segments.csv");
  EXPECT_EQ(used.size(), 16u);  // 4 iterations x 4 segments, all from actor 0
  for (const auto& u : used) EXPECT_EQ(u.actor_id, 0u);

  // --resume with a second actor keeps the CA and the identities it has and adds actor-1's.
  const std::string ca = testing::ReadText(run + "/security/ca.pem");
  const std::string actor0 = testing::ReadText(run + "/security/identities/actor-0.pem");
  std::vector<std::string> resume =
      SecureLaunch(testing::WriteConfig(dir, "dist { max_iterations: 40 }"), run, domain, tag);
  resume[6] = "2";  // --actors
  resume.push_back("--resume");
  ASSERT_TRUE(sup.Start({"resume", resume, dir / "resume.log", false}).ok());
  ASSERT_EQ(testing::WaitExit(sup, "resume", 90s), 0) << testing::ReadText(dir / "resume.log");
  EXPECT_EQ(testing::ReadText(run + "/security/ca.pem"), ca);
  EXPECT_EQ(testing::ReadText(run + "/security/identities/actor-0.pem"), actor0);
  const auto resumed = ReadCsv(run + "/metrics.csv");
  ASSERT_EQ(resumed.size(), 40u);
  // The new actor joined with its new identity: its status reached the learner.
  EXPECT_TRUE(std::any_of(resumed.begin(), resumed.end(), [](const auto& row) {
    return row.at("actors_alive") == "2";
  })) << testing::ReadText(run + "/logs/actor-1.log");
}

TEST(SecureRunTest, OutsidersGetNoDataAndTheirSegmentsAreNotUsed) {
  const int domain = 72;
  const std::string tag = "s301_" + std::to_string(getpid());
  TempDir dir("secure_outsiders");
  const std::string run = dir / "run";
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  // An identity for this very domain and tag, from a CA of its own.
  ASSERT_EQ(MakeIdentities(dir, dir / "other", domain, tag, {"actor-0"}), 0)
      << testing::ReadText(dir / "make_identities.log");
  proc::Supervisor sup;
  ASSERT_TRUE(
      sup.Start({"launch", SecureLaunch(config, run, domain, tag), dir / "launch.log", false})
          .ok());
  ASSERT_TRUE(WaitFor([&] { return ReadCsv(run + "/metrics.csv").size() >= 2; }, 60s))
      << testing::ReadText(dir / "launch.log");

  // Control: with the run's monitor identity this process does receive the learner's data.
  {
    auto p = Join(domain, tag, kBaseUri + ",file://" + run + "/security/monitor.xml");
    ASSERT_TRUE(p.ok()) << p.message();
    auto metrics = dds::MetricsSubscriber::Create(p.value());
    ASSERT_TRUE(metrics.ok()) << metrics.message();
    std::vector<dds::LearnerMetrics> got;
    ASSERT_TRUE(WaitFor(
        [&] {
          StatusOr<size_t> n = metrics.value()->Take(&got, 4, 100ms);
          return n.ok() && !got.empty();
        },
        20s));
    EXPECT_GE(got.back().iteration, 1u);
  }
  // truav-monitor --run-dir joins with the run's monitor identity and sees the learner's metrics
  // (--domain, --tag: the run's config.pbtxt keeps the config's, not the launcher's overrides).
  {
    proc::Supervisor mon;
    ASSERT_TRUE(mon.Start({"monitor",
                           {TRUAV_MONITOR_BIN, "--run-dir", run, "--domain", std::to_string(domain),
                            "--tag", tag, "--once", "--wait-s", "8"},
                           dir / "monitor.json",
                           false})
                    .ok());
    EXPECT_EQ(testing::WaitExit(mon, "monitor", 30s), 0);
    google::protobuf::Struct snap;
    const std::string text = testing::ReadText(dir / "monitor.json");
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text, &snap).ok()) << text;
    ASSERT_TRUE(snap.fields().at("learner").has_struct_value()) << text;
    EXPECT_GE(snap.fields().at("learner").struct_value().fields().at("iteration").number_value(),
              1);
  }
  // No certificate at all.
  {
    auto p = Join(domain, tag, kBaseUri);
    ASSERT_TRUE(p.ok()) << p.message();
    auto discovery = dds::ParticipantDiscovery::Create(p.value());
    ASSERT_TRUE(discovery.ok()) << discovery.message();
    const IntrusionResult r = Intrude(p.value(), 6s);
    // What stays visible (docs/security.md): that the run's participants exist, with their
    // user_data (role, run tag, pid, host) from the participant announcements.
    auto alive = discovery.value()->Alive();
    ASSERT_TRUE(alive.ok()) << alive.message();
    int learners_seen = 0;
    for (const auto& d : alive.value()) {
      learners_seen += d.user_data.find("role=learner tag=" + tag) != std::string::npos ? 1 : 0;
    }
    EXPECT_EQ(learners_seen, 1);
    EXPECT_EQ(r.weights_received, 0u);
    EXPECT_EQ(r.segment_readers_matched, 0u);
    EXPECT_GT(r.segments_written, 0u);
  }
  // An actor's certificate from another CA (whose own permissions allow what it tries).
  {
    auto p = Join(domain, tag, kBaseUri + ",file://" + dir / "other/actor-0.xml");
    ASSERT_TRUE(p.ok()) << p.message();
    const IntrusionResult r = Intrude(p.value(), 6s);
    EXPECT_EQ(r.weights_received, 0u);
    EXPECT_EQ(r.segment_readers_matched, 0u);
    EXPECT_GT(r.segments_written, 0u);
  }
  const size_t rows_before_stop = ReadCsv(run + "/metrics.csv").size();
  EXPECT_EQ(testing::Terminate(sup, "launch", 60s), 0) << testing::ReadText(dir / "launch.log");
  // The run went on training meanwhile, and used only the real actor's segments.
  EXPECT_GE(rows_before_stop, 4u);
  const auto used = ReadAudit(run + "/segments.csv");
  ASSERT_GE(used.size(), 4 * rows_before_stop);
  std::set<unsigned> actors;
  for (const auto& u : used) actors.insert(u.actor_id);
  EXPECT_EQ(actors, std::set<unsigned>{0u});
}

TEST(SecureRunTest, AnActorIdentityCannotPublishWeights) {
  const int domain = 73;
  const std::string tag = "s302_" + std::to_string(getpid());
  TempDir dir("secure_perms");
  const std::string sec = dir / "security";
  ASSERT_EQ(MakeIdentities(dir, sec, domain, tag, {"learner", "actor-0", "monitor"}), 0)
      << testing::ReadText(dir / "make_identities.log");
  {
    auto p = Join(domain, tag, kBaseUri + ",file://" + sec + "/actor-0.xml");
    ASSERT_TRUE(p.ok()) << p.message();
    auto weights = dds::WeightsPublisher::Create(p.value());
    ASSERT_FALSE(weights.ok());
    EXPECT_NE(weights.message().find("Not Allowed By Security"), std::string::npos)
        << weights.message();
    EXPECT_FALSE(dds::MetricsPublisher::Create(p.value()).ok());
    // What an actor does is allowed.
    EXPECT_TRUE(dds::SegmentPublisher::Create(p.value()).ok());
    EXPECT_TRUE(dds::ActorStatusPublisher::Create(p.value()).ok());
    EXPECT_TRUE(dds::WeightsSubscriber::Create(p.value()).ok());
  }
  {
    auto p = Join(domain, tag, kBaseUri + ",file://" + sec + "/monitor.xml");
    ASSERT_TRUE(p.ok()) << p.message();
    EXPECT_FALSE(dds::ActorStatusPublisher::Create(p.value()).ok());
    EXPECT_FALSE(dds::SegmentPublisher::Create(p.value()).ok());
    EXPECT_TRUE(dds::MetricsSubscriber::Create(p.value()).ok());
  }
  {
    auto p = Join(domain, tag, kBaseUri + ",file://" + sec + "/learner.xml");
    ASSERT_TRUE(p.ok()) << p.message();
    EXPECT_TRUE(dds::WeightsPublisher::Create(p.value()).ok());
    EXPECT_FALSE(dds::SegmentPublisher::Create(p.value()).ok());
  }
  // Another run's tag on the same domain: none of its topics.
  {
    auto p = Join(domain, tag + "_x", kBaseUri + ",file://" + sec + "/actor-0.xml");
    ASSERT_TRUE(p.ok()) << p.message();
    EXPECT_FALSE(dds::SegmentPublisher::Create(p.value()).ok());
  }
}

TEST(SecureRunTest, AMissingOrMalformedSecurityFileIsNamed) {
  const int domain = 74;
  const std::string tag = "s303_" + std::to_string(getpid());
  TempDir dir("secure_missing");
  const std::string sec = dir / "security";
  ASSERT_EQ(MakeIdentities(dir, sec, domain, tag, {"actor-0"}), 0)
      << testing::ReadText(dir / "make_identities.log");
  const std::string key = sec + "/identities/actor-0_key.pem";
  const std::string governance = sec + "/governance.p7s";
  fs::rename(key, key + ".gone");
  auto p = Join(domain, tag, kBaseUri + ",file://" + sec + "/actor-0.xml");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("PrivateKey file " + key), std::string::npos) << p.message();
  fs::rename(key + ".gone", key);
  std::ofstream(governance) << "<dds>not signed</dds>\n";
  p = Join(domain, tag, kBaseUri + ",file://" + sec + "/actor-0.xml");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("Governance file " + governance), std::string::npos) << p.message();

  // truav-launch --secure fails at once, naming the directory, when it cannot make it.
  const std::string run = dir / "blocked_run";
  fs::create_directories(run);
  std::ofstream(run + "/security") << "a file where the directory should be\n";
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"launch", SecureLaunch(testing::WriteConfig(dir), run, domain, tag),
                         dir / "launch.log", false})
                  .ok());
  EXPECT_EQ(testing::WaitExit(sup, "launch", 30s), 1);
  EXPECT_NE(testing::ReadText(dir / "launch.log").find(run + "/security: cannot create"),
            std::string::npos)
      << testing::ReadText(dir / "launch.log");
}

}  // namespace
}  // namespace truav::learner
