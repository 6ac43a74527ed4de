#include "common/control/mpc_controller.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/config/load.h"
#include "tests/common/all_disturbances.h"

namespace truav::control {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sim::SimParams Params() {
  auto cfg = config::LoadRunConfig("configs/paper.pbtxt");
  EXPECT_TRUE(cfg.ok()) << cfg.message();
  return sim::MakeParams(cfg.value().sim());
}

// The schema's defaults (control.mpc), as truav-eval flies them.
MpcOptions DefaultOptions() {
  auto control = config::ControlSection(config::RunConfig(), "defaults");
  EXPECT_TRUE(control.ok()) << control.message();
  return MpcOptionsFromConfig(control.value().mpc());
}

TEST(MpcControllerTest, FliesTheTransitionFromTheLevelStart) {
  const sim::SimParams p = Params();
  sim::BatchEnv::Options o;
  o.num_envs = 1;
  o.auto_reset = false;
  o.initial = sim::InitialMode::kLevel;
  sim::BatchEnv env(p, o);
  MpcController mpc(p, DefaultOptions(), 1);
  mpc.Reset(0);
  sim::StepResult r;
  double a[sim::kActDim];
  int steps = 0;
  while (env.active(0)) {
    mpc.Act(env, a);
    env.Step(a, &r);
    ++steps;
    ASSERT_FALSE(r.terminated[0]) << "crashed at step " << steps;
  }
  EXPECT_EQ(steps, 200);
  const sim::Snapshot s = env.snapshot(0);
  // The default success criterion, value by value (configs/paper.pbtxt, sim.success).
  EXPECT_LE(std::abs(s.euler_rad.x()), 5.0 * kDeg);
  EXPECT_LE(std::abs(s.euler_rad.y()), 5.0 * kDeg);
  EXPECT_LE(std::abs(s.euler_rad.z()), 5.0 * kDeg);
  EXPECT_LE(std::abs(s.position_W.z() - 5.0), 1.0);
  EXPECT_LE(std::abs(s.position_W.y()), 1.0);
  EXPECT_GE(s.velocity_W.x(), 8.0);
  EXPECT_EQ(mpc.rollout_steps() > 0, true);
}

// The planner knows the nominal model only: built from a config with every disturbance on, it
// plans exactly what it plans from the clean config, from the same state.
TEST(MpcControllerTest, PlansOnTheNominalModelOnly) {
  auto cfg = config::LoadRunConfig("configs/paper.pbtxt");
  ASSERT_TRUE(cfg.ok()) << cfg.message();
  config::SimConfig disturbed = cfg.value().sim();
  ASSERT_TRUE(google::protobuf::TextFormat::MergeFromString(
      std::string("disturbances { ") + testing::kAllDisturbances + " }", &disturbed));
  const sim::SimParams clean_p = sim::MakeParams(cfg.value().sim());
  const sim::SimParams disturbed_p = sim::MakeParams(disturbed);
  MpcOptions opt = DefaultOptions();
  opt.samples = 64;
  MpcController clean(clean_p, opt, 1), noisy(disturbed_p, opt, 1);
  sim::BatchEnv env(clean_p, {.num_envs = 1, .seed = 4, .auto_reset = false});
  const sim::InstanceState start = env.instance_state(0);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(clean.ActOne(0, 4, start), noisy.ActOne(0, 4, start)) << "step " << t;
  }
  // ... and the model it plans on matters: another airframe mass plans otherwise.
  sim::SimParams heavy_p = clean_p;
  heavy_p.mass_kg *= 1.1;
  MpcController heavy(heavy_p, opt, 1);
  MpcController again(clean_p, opt, 1);
  EXPECT_NE(again.ActOne(0, 4, start), heavy.ActOne(0, 4, start));
}

// Same options, same seed, same state: the same actions, on any instance; another seed differs.
TEST(MpcControllerTest, IsDeterministicPerEpisodeAndSeed) {
  const sim::SimParams p = Params();
  MpcOptions opt = DefaultOptions();
  opt.samples = 32;
  sim::BatchEnv env(p, {.num_envs = 1, .seed = 2, .auto_reset = false});
  const sim::InstanceState start = env.instance_state(0);
  MpcController a(p, opt, 3), b(p, opt, 3);
  EXPECT_EQ(a.ActOne(0, 11, start), b.ActOne(2, 11, start));
  opt.seed = 1;
  MpcController c(p, opt, 1);
  EXPECT_NE(a.ActOne(1, 11, start), c.ActOne(0, 11, start));
}

// The planner's cost ranks what the criterion ranks: a crash above any flight, a state outside
// a success bound at the episode's end above one inside it.
TEST(MpcCostTest, RanksCrashesAndMissedBoundsAboveSuccess) {
  const sim::SimParams p = Params();
  sim::BatchEnv env(
      p, {.num_envs = 2, .seed = 0, .auto_reset = false, .initial = sim::InitialMode::kLevel});
  sim::InstanceState s = env.instance_state(0);
  s.step = p.step_limit - 1;
  // Level at the target, flying 10 m/s forward: inside every bound.
  s.x[sim::kVx] = 10.0;
  env.SetInstanceState(0, s);
  // The same 2 m low: outside the altitude bound.
  s.x[sim::kPz] -= 2.0;
  env.SetInstanceState(1, s);
  const MpcCost cost(p);
  EXPECT_LT(cost.EpisodeEnd(env, 0), 1.0);
  EXPECT_GT(cost.EpisodeEnd(env, 1), cost.EpisodeEnd(env, 0) + 100.0);
  EXPECT_GT(cost.Crash(0), cost.EpisodeEnd(env, 1) + 200 * cost.Running(env, 1, p.step_limit));
  EXPECT_GT(cost.Crash(10), cost.Crash(0));
}

}  // namespace
}  // namespace truav::control
