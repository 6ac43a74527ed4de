#include "common/control/feasibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "common/config/load.h"
#include "common/control/pid_controller.h"
#include "common/eval/feasibility_cli.h"
#include "tests/common/temp_dir.h"

namespace truav::control {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sim::SimParams Params() {
  auto cfg = config::LoadRunConfig("configs/paper.pbtxt");
  EXPECT_TRUE(cfg.ok()) << cfg.message();
  return sim::MakeParams(cfg.value().sim());
}

FeasibilityOptions DefaultOptions() {
  auto control = config::ControlSection(config::RunConfig(), "defaults");
  EXPECT_TRUE(control.ok()) << control.message();
  return FeasibilityOptionsFromConfig(control.value().feasibility());
}

// The first of episodes 0..63 of seed 0 that the PID baseline fails, with the actions it flew.
eval::Flown FirstPidFailure(const sim::SimParams& p) {
  std::vector<uint64_t> ids;
  for (uint64_t i = 0; i < 64; ++i) ids.push_back(i);
  PidController pid(p, PidGains{}, 64);
  for (eval::Flown& f : eval::FlyRecorded(p, pid, 0, sim::InitialMode::kRandom, ids, 64)) {
    if (!f.record.success) return f;
  }
  ADD_FAILURE() << "the PID baseline flies episodes 0..63 of seed 0 to success";
  return {};
}

// A start the PID baseline fails is saved, and the saving sequence flies it to success when
// replayed alone on a fresh environment; the PID's own sequence, replayed the same way, fails as
// the PID did (the replay is the closed-loop flight, bit for bit).
TEST(FeasibilityTest, SavesAStartThePidFailsWithASequenceThatReplays) {
  const sim::SimParams p = Params();
  const eval::Flown pid = FirstPidFailure(p);
  ASSERT_EQ(pid.actions.size(), static_cast<size_t>(p.step_limit) * sim::kActDim);
  const FlightEnd pid_replay =
      Replay(p, 0, sim::InitialMode::kRandom, pid.record.episode_id, pid.actions);
  EXPECT_FALSE(pid_replay.success);
  EXPECT_EQ(pid_replay.crashed, pid.record.terminated);
  EXPECT_EQ(pid_replay.steps, pid.record.length_steps);

  FeasibilitySearch search(p, 0, sim::InitialMode::kRandom, DefaultOptions());
  const FeasibilityResult r = search.Search(pid.record.episode_id, pid.actions);
  EXPECT_FALSE(r.initial_success);
  ASSERT_TRUE(r.saved) << "episode " << r.episode_id << " not saved in " << r.iterations
                       << " iterations; worst bound at " << r.best.worst_fraction;
  EXPECT_EQ(r.rollouts, static_cast<uint64_t>(r.iterations) * 256 + 1);
  const FlightEnd replay = Replay(p, 0, sim::InitialMode::kRandom, r.episode_id, r.actions);
  EXPECT_TRUE(replay.success);
  EXPECT_FALSE(replay.crashed);
  EXPECT_EQ(replay.steps, p.step_limit);
  EXPECT_LE(replay.worst_fraction, 1.0);
  EXPECT_GE(replay.attitude_margin_rad, 0.0);
  EXPECT_GE(replay.altitude_margin_m, 0.0);
  EXPECT_GE(replay.lateral_margin_m, 0.0);
  EXPECT_GE(replay.speed_margin_m_s, 0.0);
}

// The margins of a hand-made last state, bound by bound.
TEST(FeasibilityTest, MarginsAreTheRoomLeftToEachBound) {
  const sim::SimParams p = Params();
  sim::Snapshot s;
  s.step = p.step_limit;
  s.euler_rad = {1.0 * kDeg, -4.0 * kDeg, 2.0 * kDeg};
  s.position_W = {30.0, -0.25, 5.5};
  s.velocity_W = {9.0, 0.0, 0.0};
  const FlightEnd e = MeasureEnd(p, s, false);
  EXPECT_TRUE(e.success);
  EXPECT_NEAR(e.attitude_margin_rad, 1.0 * kDeg, 1e-12);
  EXPECT_NEAR(e.altitude_margin_m, 0.5, 1e-12);
  EXPECT_NEAR(e.lateral_margin_m, 0.75, 1e-12);
  EXPECT_NEAR(e.speed_margin_m_s, 1.0, 1e-12);
  EXPECT_NEAR(e.worst_fraction, 0.8, 1e-12);  // the attitude's 4 of 5 deg
  s.velocity_W.x() = 7.5;
  const FlightEnd slow = MeasureEnd(p, s, false);
  EXPECT_FALSE(slow.success);
  EXPECT_NEAR(slow.worst_fraction, 1.25, 1e-12);  // 2.5 m/s short of 10, of a room of 2
  EXPECT_FALSE(MeasureEnd(p, s, true).success);
  s.velocity_W.x() = 9.0;
  s.step = p.step_limit - 1;
  EXPECT_FALSE(MeasureEnd(p, s, false).success);
}

TEST(FeasibilityTest, RefusesBadOptionsByName) {
  FeasibilityOptions o = DefaultOptions();
  EXPECT_TRUE(ValidateFeasibilityOptions(o, 200).ok());
  o.knots = 201;
  Status s = ValidateFeasibilityOptions(o, 200);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("knots: must be in [2, max_steps = 200] (got 201)"), std::string::npos)
      << s.message();
  o = DefaultOptions();
  o.elite_fraction = 0.001;
  s = ValidateFeasibilityOptions(o, 200);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("elite_fraction"), std::string::npos) << s.message();
  o = DefaultOptions();
  o.min_std = 1;
  EXPECT_FALSE(ValidateFeasibilityOptions(o, 200).ok());
}

TEST(FeasibilityTest, ReadsTheFailuresOfAFinalsCsv) {
  testing::TempDir dir("finals");
  const std::string path = dir.path() + "/finals.csv";
  {
    std::ofstream f(path);
    f << "episode,steps,survived,success,failure\n"
         "0,200,1,1,none\n3,150,0,0,crash\n7,200,1,0,attitude\n";
  }
  auto failed = eval::FailedEpisodes(path);
  ASSERT_TRUE(failed.ok()) << failed.message();
  EXPECT_EQ(failed.value(), (std::vector<uint64_t>{3, 7}));
  {
    std::ofstream f(path);
    f << "episode,steps,survived,success,failure\n0,200,1,1,none\n3,150,0,x,crash\n";
  }
  failed = eval::FailedEpisodes(path);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find(path + ":3: success: must be 0 or 1 (got 'x')"),
            std::string::npos)
      << failed.message();
  {
    std::ofstream f(path);
    f << "id,ok\n1,0\n";
  }
  failed = eval::FailedEpisodes(path);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find("not a finals.csv"), std::string::npos) << failed.message();
}

}  // namespace
}  // namespace truav::control
