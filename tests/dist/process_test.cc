// The distributed run as real processes over real DDS on loopback (deploy/cyclonedds-local.xml):
// truav-learner, truav-actor, truav-launch and truav-monitor as built. Each test uses its own
// domain id (60-70) and run tag, a small fast config (tests/dist/small.pbtxt), and kills its
// processes on exit (proc::Supervisor's destructor).
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "common/config/load.h"
#include "common/dds/dds.h"
#include "common/policy/policy_file.h"
#include "dist_test_util.h"
#include "learner/checkpoint.h"
#include "tests/common/process_util.h"

namespace truav::learner {
namespace {

using namespace std::chrono_literals;
using testing::ReadAudit;
using testing::ReadCsv;
using testing::TempDir;
using testing::WaitFor;
using truav::testing::ProcessAlive;

std::shared_ptr<dds::Participant> Join(uint32_t domain, const std::string& tag) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.run_tag = tag;
  o.config = "file://" + dds::DefaultLocalConfigPath();
  auto p = dds::Participant::Create(o);
  EXPECT_TRUE(p.ok()) << p.message();
  return p.ok() ? p.value() : nullptr;
}

// Latest metrics row count of a run dir.
size_t Rows(const TempDir& dir) { return ReadCsv(dir / "metrics.csv").size(); }

// Every segment used at most once and within the lag bound: iteration i updates the policy of
// version i - 1 with segments of versions i - 1 - max_lag ... i - 1. Returns the largest lag seen.
long long ExpectAuditClean(const std::string& path, size_t segments_per_iteration,
                           long long max_lag = 0) {
  const auto used = ReadAudit(path);
  EXPECT_FALSE(used.empty()) << path;
  std::set<std::tuple<unsigned, unsigned, unsigned long long, unsigned long long>> keys;
  std::map<long long, size_t> per_iteration;
  long long max_seen = 0;
  for (const auto& u : used) {
    EXPECT_TRUE(keys.insert({u.actor_id, u.env_instance, u.incarnation, u.seq}).second)
        << "segment used twice: actor " << u.actor_id << " instance " << u.env_instance << " seq "
        << u.seq;
    const long long behind = u.iteration - 1 - static_cast<long long>(u.policy_version);
    EXPECT_GE(behind, 0) << "segment ahead of the policy in iteration " << u.iteration;
    EXPECT_LE(behind, max_lag) << "segment beyond the lag bound in iteration " << u.iteration;
    max_seen = std::max(max_seen, behind);
    ++per_iteration[u.iteration];
  }
  for (const auto& [it, n] : per_iteration) EXPECT_EQ(n, segments_per_iteration) << it;
  return max_seen;
}

// Runs truav-monitor --once and parses its JSON.
google::protobuf::Struct MonitorOnce(int domain, const std::string& tag, const TempDir& dir) {
  proc::Supervisor sup;
  const std::string out = dir / "monitor.json";
  EXPECT_TRUE(sup.Start({"monitor",
                         {TRUAV_MONITOR_BIN, "--domain", std::to_string(domain), "--tag", tag,
                          "--once", "--wait-s", "8"},
                         out,
                         false})
                  .ok());
  EXPECT_EQ(testing::WaitExit(sup, "monitor", 20s), 0);
  google::protobuf::Struct s;
  const std::string text = testing::ReadText(out);
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text, &s).ok()) << text;
  return s;
}

int CountRole(const google::protobuf::Struct& s, const std::string& role) {
  int n = 0;
  for (const auto& v : s.fields().at("participants").list_value().values()) {
    n += v.struct_value().fields().at("role").string_value() == role ? 1 : 0;
  }
  return n;
}

TEST(DistProcessTest, TrainsOverDdsAndMonitorSeesBothParticipants) {
  const int domain = 60;
  const std::string tag = "t200_" + std::to_string(getpid());
  TempDir dir("train");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"learner", testing::Learner(config, dir.path(), domain, tag),
                         dir / "learner.log", false})
                  .ok());
  ASSERT_TRUE(
      sup.Start({"actor", testing::Actor(config, 0, domain, tag), dir / "actor.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(dir) >= 3; }, 30s))
      << testing::ReadText(dir / "learner.log");

  const google::protobuf::Struct snap = MonitorOnce(domain, tag, dir);
  EXPECT_EQ(CountRole(snap, "learner"), 1);
  EXPECT_EQ(CountRole(snap, "actor"), 1);
  ASSERT_TRUE(snap.fields().at("learner").has_struct_value()) << "no metrics seen";
  EXPECT_GE(snap.fields().at("learner").struct_value().fields().at("iteration").number_value(), 1);
  ASSERT_EQ(snap.fields().at("actors").list_value().values_size(), 1);
  EXPECT_TRUE(snap.fields()
                  .at("actors")
                  .list_value()
                  .values(0)
                  .struct_value()
                  .fields()
                  .at("alive")
                  .bool_value());

  EXPECT_EQ(testing::Terminate(sup, "learner"), 0);  // SIGTERM: final checkpoint, exit 0
  EXPECT_EQ(testing::Terminate(sup, "actor"), 0);
  const auto rows = ReadCsv(dir / "metrics.csv");
  ASSERT_GE(rows.size(), 3u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(std::stoul(rows[i].at("iteration")), i + 1);  // the version advances by one
    EXPECT_EQ(std::stoul(rows[i].at("policy_version")), i + 1);
    EXPECT_EQ(std::stoul(rows[i].at("env_steps")), (i + 1) * 200);
  }
  StatusOr<learner::Learner> ck = learner::LoadLearner(dir / "checkpoint.bin");
  ASSERT_TRUE(ck.ok()) << ck.message();
  EXPECT_EQ(static_cast<size_t>(ck.value().iteration()), rows.size());
  ExpectAuditClean(dir / "segments.csv", 4);
}

TEST(DistProcessTest, LateActorReceivesTheCurrentWeightsAtOnce) {
  const int domain = 61;
  const std::string tag = "t201_" + std::to_string(getpid());
  TempDir dir("late");
  // The learner publishes its weights again only after waiting weights_wait_timeout_s with
  // nothing arriving: at 120 s, not within this test, so the late actor can only start from the
  // sample the topic keeps for late joiners.
  const std::string config =
      testing::WriteConfig(dir, "dist { max_iterations: 100000 weights_wait_timeout_s: 120 }");
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"learner", testing::Learner(config, dir.path(), domain, tag),
                         dir / "learner.log", false})
                  .ok());
  ASSERT_TRUE(
      sup.Start({"actor-0", testing::Actor(config, 0, domain, tag), dir / "a0.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(dir) >= 3; }, 30s));
  EXPECT_EQ(testing::Terminate(sup, "actor-0"), 0);
  auto p = Join(domain, tag);
  ASSERT_TRUE(p);
  // The current version, as the weights topic has it (it keeps the latest for late joiners):
  // the learner may still finish an iteration from segments already received, so this reader
  // keeps reading while the new actor starts; `current` is the newest version published so far.
  auto weights = dds::WeightsSubscriber::Create(p);
  ASSERT_TRUE(weights.ok()) << weights.message();
  uint64_t current = 0;
  auto read_weights = [&] {
    std::vector<dds::PolicyWeights> w;
    (void)weights.value()->Take(&w, 100, 100ms);
    for (const auto& x : w) current = std::max(current, x.version);
  };
  ASSERT_TRUE(WaitFor(
      [&] {
        read_weights();
        return current >= 2;
      },
      20s))
      << "no weights of version 2 or later on the topic (newest " << current << ")";
  const uint64_t before_join = current;
  auto status = dds::ActorStatusSubscriber::Create(p);
  ASSERT_TRUE(status.ok());
  ASSERT_TRUE(
      sup.Start({"actor-1", testing::Actor(config, 1, domain, tag), dir / "a1.log", false}).ok());
  // Its log names the version it started with: at least the one current when it joined, at
  // most the newest published (not 0, not one it waited for).
  uint64_t started_with = 0;
  const bool got = WaitFor(
      [&] {
        read_weights();
        const std::string log = testing::ReadText(dir / "a1.log");
        const std::string key = "actor 1: policy version ";
        const size_t at = log.find(key);
        if (at == std::string::npos) return false;
        started_with = std::stoull(log.substr(at + key.size()));
        return true;
      },
      60s);
  ASSERT_TRUE(got) << testing::ReadText(dir / "a1.log");
  read_weights();
  EXPECT_GE(started_with, before_join);
  EXPECT_LE(started_with, current);
  // Its status reports it, and the learner carries on with it.
  uint64_t seen = 0;
  EXPECT_TRUE(WaitFor(
      [&] {
        std::vector<dds::ActorStatus> st;
        (void)status.value()->Take(&st, 100, 100ms);
        for (const auto& s : st) {
          if (s.actor_id == 1) seen = std::max(seen, s.policy_version);
        }
        return seen >= started_with;
      },
      30s));
  const size_t rows = Rows(dir);
  EXPECT_TRUE(WaitFor([&] { return Rows(dir) >= rows + 2; }, 20s));
  EXPECT_EQ(testing::Terminate(sup, "learner"), 0);
  ExpectAuditClean(dir / "segments.csv", 4);
}

// truav-launch with one actor on (domain, tag) for `config` into `run`.
std::vector<std::string> LaunchArgs(const std::string& config, const std::string& run, int domain,
                                    const std::string& tag) {
  return {TRUAV_LAUNCH_BIN,       "--config", config, "--run-dir", run, "--actors", "1", "--domain",
          std::to_string(domain), "--tag",    tag};
}

// Runs one truav-launch to its exit, logging to <dir>/<name>.log; its exit code.
int RunLaunchToExit(const TempDir& dir, const std::string& name,
                    const std::vector<std::string>& argv, std::chrono::seconds timeout) {
  proc::Supervisor sup;
  EXPECT_TRUE(sup.Start({name, argv, dir / (name + ".log"), false}).ok());
  return testing::WaitExit(sup, name, timeout);
}

// The pid of the first actor whose status arrives with a pid other than `other` (0: any), or 0
// when none does within the timeout.
int32_t ActorPid(dds::ActorStatusSubscriber& status, int32_t other,
                 std::chrono::milliseconds timeout) {
  int32_t pid = 0;
  WaitFor(
      [&] {
        std::vector<dds::ActorStatus> st;
        (void)status.Take(&st, 100, 100ms);
        for (const auto& s : st) {
          if (s.pid != other) pid = s.pid;
        }
        return pid > 0;
      },
      timeout);
  return pid;
}

TEST(DistProcessTest, KilledActorIsRestartedByLauncherAndNoSegmentIsUsedTwice) {
  const int domain = 62;
  const std::string tag = "t202_" + std::to_string(getpid());
  TempDir dir("kill_actor");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  const std::string run = dir / "run";
  proc::Supervisor sup;
  std::vector<std::string> launch = LaunchArgs(config, run, domain, tag);
  launch.push_back("--record-segments");
  ASSERT_TRUE(sup.Start({"launch", launch, dir / "launch.log", false}).ok());
  auto p = Join(domain, tag);
  ASSERT_TRUE(p);
  auto status = dds::ActorStatusSubscriber::Create(p);
  ASSERT_TRUE(status.ok());
  auto rows = [&] { return ReadCsv(run + "/metrics.csv").size(); };
  ASSERT_TRUE(WaitFor([&] { return rows() >= 3; }, 30s)) << testing::ReadText(dir / "launch.log");
  // The actor's pid from its status.
  const int32_t pid = ActorPid(*status.value(), 0, 10s);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const size_t before = rows();
  EXPECT_GT(ActorPid(*status.value(), pid, 20s), 0) << "no restarted actor";
  EXPECT_TRUE(WaitFor([&] { return rows() >= before + 3; }, 30s)) << "training did not resume";
  EXPECT_EQ(testing::Terminate(sup, "launch", 40s), 0);
  const std::string log = testing::ReadText(dir / "launch.log");
  EXPECT_NE(log.find("actor-0 killed by signal 9; restarted"), std::string::npos) << log;
  EXPECT_NE(log.find("learner: "), std::string::npos) << "learner progress not echoed";
  EXPECT_TRUE(learner::LoadLearner(run + "/checkpoint.bin").ok());
  EXPECT_NE(testing::ReadText(run + "/config.pbtxt").find("envs_per_actor: 4"), std::string::npos);
  ExpectAuditClean(run + "/segments.csv", 4);
}

// A SIGKILLed truav-launch leaves no learner or actor behind to keep training (and a second
// learner on the same run dir would be refused by its lock).
TEST(DistProcessTest, KilledLauncherTakesItsLearnerAndActorsAlong) {
  const int domain = 67;
  const std::string tag = "t207_" + std::to_string(getpid());
  TempDir dir("kill_launch");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  const std::string run = dir / "run";
  proc::Supervisor sup;
  ASSERT_TRUE(
      sup.Start({"launch", LaunchArgs(config, run, domain, tag), dir / "launch.log", false}).ok());
  auto p = Join(domain, tag);
  ASSERT_TRUE(p);
  auto status = dds::ActorStatusSubscriber::Create(p);
  ASSERT_TRUE(status.ok());
  ASSERT_TRUE(WaitFor([&] { return ReadCsv(run + "/metrics.csv").size() >= 2; }, 30s))
      << testing::ReadText(dir / "launch.log");
  const int32_t actor = ActorPid(*status.value(), 0, 10s);
  ASSERT_GT(actor, 0);
  const pid_t learner = std::stoi(testing::ReadText(run + "/learner.lock"));
  ASSERT_GT(learner, 0);
  ASSERT_TRUE(ProcessAlive(learner));
  EXPECT_EQ(sup.Stop({"launch"}, SIGKILL, testing::Scaled(10s)).size(), 1u);
  EXPECT_TRUE(WaitFor([&] { return !ProcessAlive(learner) && !ProcessAlive(actor); }, 30s))
      << "learner alive " << ProcessAlive(learner) << ", actor alive " << ProcessAlive(actor);
  // The learner got SIGTERM, so it left a checkpoint to resume from.
  EXPECT_TRUE(learner::LoadLearner(run + "/checkpoint.bin").ok());
  if (ProcessAlive(learner)) kill(learner, SIGKILL);
  if (ProcessAlive(actor)) kill(actor, SIGKILL);
}

// Without --tag, truav-launch gives the run a tag of its own (dist.run_tag "auto") and keeps it
// in the run's config.pbtxt, so two runs started alike never share one.
TEST(DistProcessTest, LaunchDerivesARunTagOfItsOwn) {
  TempDir dir("auto_tag");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 2 }");
  const std::string run = dir / "my-run";
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"launch",
                         {TRUAV_LAUNCH_BIN, "--config", config, "--run-dir", run, "--actors", "1",
                          "--domain", "68"},
                         dir / "launch.log",
                         false})
                  .ok());
  EXPECT_EQ(testing::WaitExit(sup, "launch", 60s), 0) << testing::ReadText(dir / "launch.log");
  StatusOr<config::RunConfig> kept = config::LoadRunConfig(run + "/config.pbtxt", {"dist"});
  ASSERT_TRUE(kept.ok()) << kept.message();
  const std::string tag = kept.value().dist().run_tag();
  EXPECT_EQ(tag.rfind("my_run_", 0), 0u) << tag;
  EXPECT_EQ(kept.value().dist().domain_id(), 68u);  // --domain, not the config file's
  EXPECT_NE(testing::ReadText(run + "/logs/learner.log").find("tag " + tag), std::string::npos);
  EXPECT_TRUE(learner::LoadLearner(run + "/checkpoint.bin").ok());
}

// More actors than an iteration needs: truav-launch says at start how many segments will be
// dropped as stale and what to change.
TEST(DistProcessTest, LaunchWarnsWhenActorsMakeMoreSegmentsThanAnIterationUses) {
  TempDir dir("too_many_actors");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 1 }");
  const std::string run = dir / "run";
  proc::Supervisor sup;
  std::vector<std::string> launch = LaunchArgs(config, run, 68, "t211_" + std::to_string(getpid()));
  launch[6] = "3";  // --actors 3: 12 segments per version, 4 used
  ASSERT_EQ(launch[5], "--actors");
  ASSERT_TRUE(sup.Start({"launch", launch, dir / "launch.log", false}).ok());
  EXPECT_EQ(testing::WaitExit(sup, "launch", 60s), 0) << testing::ReadText(dir / "launch.log");
  EXPECT_NE(testing::ReadText(dir / "launch.log")
                .find("make 12 segments per policy version, but an iteration uses "
                      "learn.num_envs = 4: about 67% of them will be dropped as stale. Use "
                      "--actors 1 or raise learn.num_envs to 12."),
            std::string::npos)
      << testing::ReadText(dir / "launch.log");
}

// truav-launch refuses bad arguments before it starts anything, and exits with its learner's
// exit code (128 + signal when the learner is killed).
TEST(DistProcessTest, LaunchRefusesBadArgumentsAndExitsWithTheLearnersCode) {
  TempDir dir("launch_args");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  const std::string tag = "t212_" + std::to_string(getpid());
  auto run_launch = [&](const std::string& name, const std::vector<std::string>& argv) {
    return RunLaunchToExit(dir, name, argv, 30s);
  };
  std::vector<std::string> resume = LaunchArgs(config, dir / "fresh", 68, tag);
  resume.push_back("--resume");
  EXPECT_EQ(run_launch("resume", resume), 1);
  EXPECT_NE(testing::ReadText(dir / "resume.log").find("--resume given but there is no checkpoint"),
            std::string::npos)
      << testing::ReadText(dir / "resume.log");
  EXPECT_FALSE(std::filesystem::exists(dir / "fresh/config.pbtxt"));
  std::vector<std::string> negative = LaunchArgs(config, dir / "neg", 68, tag);
  negative[6] = "-2";
  EXPECT_NE(run_launch("negative", negative), 0);
  EXPECT_NE(
      testing::ReadText(dir / "negative.log").find("--actors: Value -2 not in range 0 to 256"),
      std::string::npos)
      << testing::ReadText(dir / "negative.log");
  EXPECT_FALSE(std::filesystem::exists(dir / "neg"));
  std::vector<std::string> words = LaunchArgs(config, dir / "words", 68, tag);
  words[6] = "two";
  EXPECT_NE(run_launch("words", words), 0);
  EXPECT_NE(testing::ReadText(dir / "words.log").find("--actors"), std::string::npos)
      << testing::ReadText(dir / "words.log");

  std::vector<std::string> empty_dir = LaunchArgs(config, "", 68, tag);
  EXPECT_EQ(run_launch("empty", empty_dir), 1);
  EXPECT_NE(testing::ReadText(dir / "empty.log").find("--run-dir: must not be empty"),
            std::string::npos)
      << testing::ReadText(dir / "empty.log");
  // The run dir is checked before anything reads the config (or derives a tag from the dir).
  std::vector<std::string> empty_and_missing = LaunchArgs(dir / "missing.pbtxt", "", 68, tag);
  EXPECT_EQ(run_launch("empty_missing", empty_and_missing), 1);
  EXPECT_NE(testing::ReadText(dir / "empty_missing.log").find("--run-dir: must not be empty"),
            std::string::npos)
      << testing::ReadText(dir / "empty_missing.log");

  // A learner killed under the launcher: the launcher's exit code is 128 + SIGKILL.
  const std::string run = dir / "run";
  proc::Supervisor sup;
  ASSERT_TRUE(
      sup.Start({"launch", LaunchArgs(config, run, 68, tag), dir / "launch.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return ReadCsv(run + "/metrics.csv").size() >= 1; }, 30s))
      << testing::ReadText(dir / "launch.log");
  const pid_t learner = std::stoi(testing::ReadText(run + "/learner.lock"));
  ASSERT_GT(learner, 0);
  ASSERT_EQ(kill(learner, SIGKILL), 0);
  EXPECT_EQ(testing::WaitExit(sup, "launch", 30s), 128 + SIGKILL)
      << testing::ReadText(dir / "launch.log");
}

// A refused --resume (a corrupt checkpoint) leaves the run directory as it was: the run's
// config.pbtxt is not rewritten with the refused config.
TEST(DistProcessTest, RefusedResumeLeavesTheRunConfigUntouched) {
  TempDir dir("refused_resume");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 3 }");
  const std::string run = dir / "run";
  std::filesystem::create_directories(run);
  std::ofstream(run + "/config.pbtxt") << "# the config of the first start\n";
  std::ofstream(run + "/checkpoint.bin") << "not a checkpoint";
  proc::Supervisor sup;
  std::vector<std::string> launch = LaunchArgs(config, run, 68, "t208_" + std::to_string(getpid()));
  launch.push_back("--resume");
  ASSERT_TRUE(sup.Start({"launch", launch, dir / "launch.log", false}).ok());
  EXPECT_EQ(testing::WaitExit(sup, "launch", 30s), 1);
  EXPECT_EQ(testing::ReadText(run + "/config.pbtxt"), "# the config of the first start\n");
  EXPECT_EQ(testing::ReadText(run + "/checkpoint.bin"), "not a checkpoint");
  EXPECT_NE(testing::ReadText(dir / "launch.log").find("cannot resume"), std::string::npos)
      << testing::ReadText(dir / "launch.log");
}

// --init-from: a new run whose learner starts from another run's checkpoint trains on from it and
// says so in its config.pbtxt; a file the learner would refuse, or --init-from with --resume, is
// refused before the run directory is written.
TEST(DistProcessTest, LaunchWarmStartsFromACheckpointAndRefusesOneItCannotUse) {
  TempDir dir("warm_start");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 2 }");
  const std::string tag = "t215_" + std::to_string(getpid());
  auto run_launch = [&](const std::string& name, const std::vector<std::string>& argv) {
    return RunLaunchToExit(dir, name, argv, 60s);
  };
  const std::string first = dir / "first", second = dir / "second";
  ASSERT_EQ(run_launch("first", LaunchArgs(config, first, 69, tag)), 0)
      << testing::ReadText(dir / "first.log");
  std::vector<std::string> warm = LaunchArgs(config, second, 69, tag);
  warm.insert(warm.end(), {"--init-from", first + "/checkpoint.bin"});
  ASSERT_EQ(run_launch("second", warm), 0) << testing::ReadText(dir / "second.log");
  EXPECT_NE(testing::ReadText(second + "/config.pbtxt")
                .find("started from " + first + "/checkpoint.bin (--init-from)"),
            std::string::npos)
      << testing::ReadText(second + "/config.pbtxt");
  StatusOr<learner::Learner> a = learner::LoadLearner(first + "/checkpoint.bin");
  StatusOr<learner::Learner> b = learner::LoadLearner(second + "/checkpoint.bin");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(b.value().iteration(), 2);
  EXPECT_NE(b.value().params(), a.value().params());                    // it trained on
  EXPECT_GT(b.value().training_time_s(), a.value().training_time_s());  // and counts both runs

  std::ofstream(dir / "bogus.bin") << "not a checkpoint";
  std::vector<std::string> bad = LaunchArgs(config, dir / "third", 69, tag);
  bad.insert(bad.end(), {"--init-from", dir / "bogus.bin"});
  EXPECT_EQ(run_launch("bad", bad), 1);
  EXPECT_NE(testing::ReadText(dir / "bad.log").find("refuses to warm-start"), std::string::npos)
      << testing::ReadText(dir / "bad.log");
  EXPECT_FALSE(std::filesystem::exists(dir / "third/config.pbtxt"));
  std::vector<std::string> both = LaunchArgs(config, second, 69, tag);
  both.insert(both.end(), {"--resume", "--init-from", first + "/checkpoint.bin"});
  EXPECT_EQ(run_launch("both", both), 1);
  EXPECT_NE(testing::ReadText(dir / "both.log").find("give one of them"), std::string::npos)
      << testing::ReadText(dir / "both.log");
}

TEST(DistProcessTest, KilledLearnerResumesFromCheckpointAndActorFollowsWithoutRestart) {
  const int domain = 63;
  const std::string tag = "t203_" + std::to_string(getpid());
  TempDir dir("kill_learner");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"learner", testing::Learner(config, dir.path(), domain, tag),
                         dir / "learner.log", false})
                  .ok());
  ASSERT_TRUE(
      sup.Start({"actor", testing::Actor(config, 0, domain, tag), dir / "actor.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(dir) >= 5; }, 30s));
  const pid_t actor_pid = sup.pid("actor");
  ASSERT_TRUE(sup.Signal("learner", SIGKILL));
  ASSERT_EQ(testing::WaitExit(sup, "learner", 10s), 128 + SIGKILL);
  StatusOr<learner::Learner> ck = learner::LoadLearner(dir / "checkpoint.bin");
  ASSERT_TRUE(ck.ok()) << ck.message();
  const int64_t c = ck.value().iteration();
  const size_t killed_at = Rows(dir);
  EXPECT_EQ(c % 2, 0);  // checkpoint_every_iterations 2
  EXPECT_GE(c, 4);

  std::vector<std::string> argv = testing::Learner(config, dir.path(), domain, tag);
  argv.push_back("--resume");
  ASSERT_TRUE(sup.Start({"learner2", argv, dir / "learner2.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(dir) >= killed_at + 4; }, 40s))
      << testing::ReadText(dir / "learner2.log");
  EXPECT_EQ(sup.pid("actor"), actor_pid) << "the actor must not have been restarted";
  EXPECT_EQ(testing::Terminate(sup, "learner2"), 0);
  const auto rows = ReadCsv(dir / "metrics.csv");
  // The killed learner's rows up to its checkpoint, then the resumed one's from c + 1 on: the
  // iterations it redid appear once.
  ASSERT_GE(rows.size(), killed_at);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(std::stoll(rows[i].at("iteration")), static_cast<long long>(i + 1)) << i;
  }
  EXPECT_NE(
      testing::ReadText(dir / "learner2.log").find("learner at iteration " + std::to_string(c)),
      std::string::npos);
}

// Writes raw samples on the segments topic, bypassing the Publisher's own validation.
class RawSegmentWriter {
 public:
  RawSegmentWriter(std::shared_ptr<dds::Participant> p) : p_(std::move(p)) {
    topic_ = dds_create_topic(p_->handle(), dds::Wire<dds::Segment>::Descriptor(),
                              p_->topic_name(dds::TopicKind::kSegments).c_str(), nullptr, nullptr);
    dds_qos_t* qos = dds::MakeQos(dds::TopicKind::kSegments, true, {}, {});
    writer_ = dds_create_writer(p_->handle(), topic_, qos, nullptr);
    dds_delete_qos(qos);
  }
  ~RawSegmentWriter() { dds_delete(writer_); }
  bool ok() const { return topic_ > 0 && writer_ > 0; }
  // Converts msg and lets `mutate` break the C sample before writing it.
  void Write(const dds::Segment& msg, const std::function<void(truav_msg_Segment&)>& mutate) {
    truav_msg_Segment c{};
    dds::Wire<dds::Segment>::ToWire(msg, p_->run_tag(), 1, &c);
    mutate(c);
    EXPECT_EQ(dds_write(writer_, &c), DDS_RETCODE_OK);
  }
  dds_entity_t handle() const { return writer_; }

 private:
  std::shared_ptr<dds::Participant> p_;
  dds_entity_t topic_ = 0, writer_ = 0;
};

dds::Segment ValidSegment(uint32_t steps, uint64_t version, uint64_t seq) {
  dds::Segment s;
  s.incarnation = 9;
  s.actor_id = 9;
  s.policy_version = version;
  s.seq = seq;
  s.num_steps = steps;
  s.obs.assign(steps * dds::kObsDim, 0.1);
  s.actions.assign(steps * dds::kActDim, 0.0);
  s.log_probs.assign(steps, -1.0);
  s.rewards.assign(steps, 0.1);
  s.step_flags.assign(steps, 0);
  s.next_obs.assign(dds::kObsDim, 0.0);
  return s;
}

TEST(DistProcessTest, MalformedAndMismatchedSegmentsAreRejectedCountedAndSurvived) {
  const int domain = 64;
  const std::string tag = "t204_" + std::to_string(getpid());
  TempDir dir("malformed");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"learner", testing::Learner(config, dir.path(), domain, tag),
                         dir / "learner.log", false})
                  .ok());
  auto p = Join(domain, tag);
  ASSERT_TRUE(p);
  RawSegmentWriter raw(p);
  ASSERT_TRUE(raw.ok());
  auto pub = dds::SegmentPublisher::Create(p);
  ASSERT_TRUE(pub.ok());
  ASSERT_TRUE(pub.value()->WaitForSubscribers(1, 20s).ok());
  dds_instance_handle_t unused;
  (void)unused;
  // Wait until the raw writer is matched too.
  ASSERT_TRUE(WaitFor(
      [&] {
        dds_publication_matched_status_t st;
        return dds_get_publication_matched_status(raw.handle(), &st) == 0 && st.current_count > 0;
      },
      20s));
  raw.Write(ValidSegment(50, 0, 1), [](truav_msg_Segment& c) { c.schema_version = 99; });
  raw.Write(ValidSegment(50, 0, 2), [](truav_msg_Segment& c) { c.obs._length -= 1; });
  dds::Segment nan = ValidSegment(50, 0, 3);
  nan.rewards[7] = std::nan("");
  raw.Write(nan, [](truav_msg_Segment&) {});
  // Valid on the wire, but not for this run: 10 steps instead of 50, and a version from the
  // future. Both are dropped by the learner.
  // The wrong-length one goes last: the learner takes one writer's samples in order and warns
  // about it, so its warning in the log means every segment has been seen.
  ASSERT_TRUE(pub.value()->Publish(ValidSegment(50, 99, 4)).ok());
  ASSERT_TRUE(pub.value()->Publish(ValidSegment(10, 0, 5)).ok());
  ASSERT_TRUE(pub.value()->WaitForAcknowledgements(10s).ok());
  ASSERT_TRUE(dds_wait_for_acks(raw.handle(), DDS_SECS(10)) == DDS_RETCODE_OK);
  ASSERT_TRUE(WaitFor(
      [&] {
        return testing::ReadText(dir / "learner.log").find("10 steps, this run uses 50") !=
               std::string::npos;
      },
      60s))
      << testing::ReadText(dir / "learner.log");
  // Still alive and well: it stops cleanly and reports what it dropped.
  EXPECT_EQ(testing::Terminate(sup, "learner"), 0);
  const std::string log = testing::ReadText(dir / "learner.log");
  EXPECT_NE(log.find("3 rejected by validation (schema_version 1, sizes 1, non_finite 1)"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("1 ahead, 0 duplicate, 0 seq jumps, 1 wrong length"), std::string::npos)
      << log;
  EXPECT_EQ(Rows(dir), 0u);
}

// A second learner on a run's domain and tag (another run directory, the same settings) refuses
// to start, naming the first; the first trains on undisturbed.
TEST(DistProcessTest, ASecondLearnerOnTheSameTagIsRefused) {
  const int domain = 58;
  const std::string tag = "t209_" + std::to_string(getpid());
  TempDir a("second_a"), b("second_b");
  const std::string config = testing::WriteConfig(a, "dist { max_iterations: 100000 }");
  proc::Supervisor sup;
  ASSERT_TRUE(
      sup.Start({"first", testing::Learner(config, a.path(), domain, tag), a / "l.log", false})
          .ok());
  ASSERT_TRUE(
      sup.Start({"actor", testing::Actor(config, 0, domain, tag), a / "a.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(a) >= 2; }, 30s)) << testing::ReadText(a / "l.log");
  ASSERT_TRUE(
      sup.Start({"second", testing::Learner(config, b.path(), domain, tag), b / "l.log", false})
          .ok());
  EXPECT_EQ(testing::WaitExit(sup, "second", 20s), 1);
  const std::string log = testing::ReadText(b / "l.log");
  EXPECT_NE(log.find("another learner (pid " + std::to_string(sup.pid("first"))), std::string::npos)
      << log;
  EXPECT_FALSE(std::filesystem::exists(b / "metrics.csv"));
  const size_t before = Rows(a);
  EXPECT_TRUE(WaitFor([&] { return Rows(a) >= before + 2; }, 30s));
  for (const char* p : {"first", "actor"}) EXPECT_EQ(testing::Terminate(sup, p), 0);
  ExpectAuditClean(a / "segments.csv", 4);
}

// A third-party reader of the segments topic with the contract's QoS that never reads does not
// slow the run down: the actors' writes never wait for it.
TEST(DistProcessTest, AStalledSegmentsReaderDoesNotStallTheRun) {
  const int domain = 59;
  const std::string tag = "t210_" + std::to_string(getpid());
  TempDir dir("stalled_reader");
  const std::string config = testing::WriteConfig(dir, "dist { max_iterations: 100000 }");
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"learner", testing::Learner(config, dir.path(), domain, tag),
                         dir / "learner.log", false})
                  .ok());
  ASSERT_TRUE(
      sup.Start({"actor", testing::Actor(config, 0, domain, tag), dir / "actor.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(dir) >= 2; }, 30s));
  // The stalled reader is a process of its own (a third-party tool), with a cache of 2 samples.
  ASSERT_TRUE(sup.Start({"stalled",
                         {TRUAV_DDS_TEST_PEER, "stall-segments", std::to_string(domain), tag, "2"},
                         dir / "stalled.log",
                         false})
                  .ok());
  ASSERT_TRUE(WaitFor(
      [&] { return testing::ReadText(dir / "stalled.log").find("matched") != std::string::npos; },
      20s))
      << testing::ReadText(dir / "stalled.log");
  const size_t before = Rows(dir);
  // A write blocked on the stalled reader would time out after 1 s and drop its rollout, so
  // the learner would get (almost) nothing.
  EXPECT_TRUE(WaitFor([&] { return Rows(dir) >= before + 10; }, 30s))
      << Rows(dir) - before << " iterations with the stalled reader";
  (void)sup.Stop({"stalled"}, SIGTERM, testing::Scaled(10s));
  EXPECT_EQ(testing::Terminate(sup, "learner"), 0);
  EXPECT_EQ(testing::Terminate(sup, "actor"), 0);
  EXPECT_EQ(testing::ReadText(dir / "actor.log").find("segments of policy version"),
            std::string::npos)
      << testing::ReadText(dir / "actor.log");
}

// The lag bound end to end over DDS: with dist.max_policy_lag 1 and 2 and two actors, the audit
// of every used segment shows none older than the bound allows and none used twice, and some
// actually lagging (so the bound is exercised, not just a lag of 0 everywhere).
TEST(DistProcessTest, LagBoundHoldsOverDds) {
  for (int lag : {1, 2}) {
    const int domain = 57;
    const std::string tag = "t213_" + std::to_string(lag) + "_" + std::to_string(getpid());
    TempDir dir("lag" + std::to_string(lag));
    const std::string config = testing::WriteConfig(
        dir, "dist { max_iterations: 100000 max_policy_lag: " + std::to_string(lag) + " }");
    proc::Supervisor sup;
    ASSERT_TRUE(sup.Start({"learner", testing::Learner(config, dir.path(), domain, tag),
                           dir / "learner.log", false})
                    .ok());
    for (int a = 0; a < 2; ++a) {
      const std::string name = "actor-" + std::to_string(a);
      ASSERT_TRUE(
          sup.Start({name, testing::Actor(config, a, domain, tag), dir / (name + ".log"), false})
              .ok());
    }
    ASSERT_TRUE(WaitFor([&] { return Rows(dir) >= 8; }, 60s))
        << testing::ReadText(dir / "learner.log");
    for (const char* p : {"learner", "actor-0", "actor-1"})
      EXPECT_EQ(testing::Terminate(sup, p), 0);
    const long long max_seen = ExpectAuditClean(dir / "segments.csv", 4, lag);
    EXPECT_GE(max_seen, 1) << "lag " << lag << ": no segment lagged at all";
  }
}

// truav-monitor --once that finds no run says so and exits non-zero, for scripts.
TEST(DistProcessTest, MonitorOnceFailsWhenNoRunAnswers) {
  TempDir dir("monitor_none");
  proc::Supervisor sup;
  ASSERT_TRUE(sup.Start({"monitor",
                         {TRUAV_MONITOR_BIN, "--domain", "56", "--tag",
                          "nobody_" + std::to_string(getpid()), "--once", "--wait-s", "1"},
                         dir / "monitor.log",
                         false})
                  .ok());
  EXPECT_EQ(testing::WaitExit(sup, "monitor", 20s), 1);
  EXPECT_NE(testing::ReadText(dir / "monitor.log").find("no run found on domain 56"),
            std::string::npos)
      << testing::ReadText(dir / "monitor.log");
}

TEST(DistProcessTest, RunsWithDifferentDomainsOrTagsDoNotSeeEachOther) {
  const std::string tag = "t205_" + std::to_string(getpid());
  TempDir a("iso_a"), b("iso_b"), c("iso_c");
  const std::string config = testing::WriteConfig(a, "dist { max_iterations: 100000 }");
  proc::Supervisor sup;
  // Run A: learner + actor on (65, tag). B: same domain, other tag. C: other domain, same tag.
  ASSERT_TRUE(
      sup.Start({"la", testing::Learner(config, a.path(), 65, tag), a / "l.log", false}).ok());
  ASSERT_TRUE(
      sup.Start({"lb", testing::Learner(config, b.path(), 65, tag + "_b"), b / "l.log", false})
          .ok());
  ASSERT_TRUE(
      sup.Start({"lc", testing::Learner(config, c.path(), 66, tag), c / "l.log", false}).ok());
  ASSERT_TRUE(sup.Start({"actor", testing::Actor(config, 0, 65, tag), a / "a.log", false}).ok());
  ASSERT_TRUE(WaitFor([&] { return Rows(a) >= 5; }, 30s));
  const google::protobuf::Struct snap_c = MonitorOnce(66, tag, c);
  EXPECT_EQ(CountRole(snap_c, "actor"), 0);
  EXPECT_EQ(CountRole(snap_c, "learner"), 1);  // only C's own learner
  EXPECT_EQ(snap_c.fields().at("actors").list_value().values_size(), 0);
  for (const char* l : {"la", "lb", "lc", "actor"}) EXPECT_EQ(testing::Terminate(sup, l), 0);
  EXPECT_EQ(Rows(b), 0u);
  EXPECT_EQ(Rows(c), 0u);
  EXPECT_NE(testing::ReadText(b / "l.log").find("waiting for segments"), std::string::npos);
  ExpectAuditClean(a / "segments.csv", 4);
}

}  // namespace
}  // namespace truav::learner
