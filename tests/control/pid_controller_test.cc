#include "common/control/pid_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/config/load.h"
#include "common/eval/evaluate.h"
#include "tests/common/test_util.h"

namespace truav::control {
namespace {

using ::truav::testing::kDeg;
using ::truav::testing::PaperConfig;
using ::truav::testing::PaperParams;

TEST(PidControllerTest, CompletesTransitionFromLevelState) {
  const sim::SimParams p = PaperParams();
  sim::BatchEnv::Options o;
  o.num_envs = 1;
  o.auto_reset = false;
  o.initial = sim::InitialMode::kLevel;
  sim::BatchEnv env(p, o);
  PidController pid(p, PidGains{}, 1);
  pid.Reset(0);
  sim::StepResult r;
  double a[sim::kActDim];
  int steps = 0;
  while (env.active(0)) {
    pid.Act(env, a);
    env.Step(a, &r);
    ++steps;
    ASSERT_FALSE(r.terminated[0]) << "crashed at step " << steps;
  }
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(r.truncated[0]);
  const sim::Snapshot s = env.snapshot(0);
  EXPECT_NEAR(s.tilt_rad, 90.0 * kDeg, 1e-9);
  // The default success criterion, value by value (configs/paper.pbtxt, sim.success).
  EXPECT_LE(std::abs(s.euler_rad.x()), 5.0 * kDeg);
  EXPECT_LE(std::abs(s.euler_rad.y()), 5.0 * kDeg);
  EXPECT_LE(std::abs(s.euler_rad.z()), 5.0 * kDeg);
  EXPECT_LE(std::abs(s.position_W.z() - 5.0), 1.0);
  EXPECT_LE(std::abs(s.position_W.y()), 1.0);
  EXPECT_GE(s.velocity_W.x(), 8.0);
}

TEST(PidControllerTest, ResetClearsIntegrators) {
  const sim::SimParams p = PaperParams();
  sim::BatchEnv::Options o;
  o.initial = sim::InitialMode::kRandom;
  o.auto_reset = false;
  sim::BatchEnv env(p, o);
  PidController pid(p, PidGains{}, 1);
  const auto first = pid.ActOne(0, env.state(0), 0.0);
  for (int k = 0; k < 20; ++k) pid.ActOne(0, env.state(0), 0.0);  // integrators move
  const auto wound = pid.ActOne(0, env.state(0), 0.0);
  pid.Reset(0);
  const auto again = pid.ActOne(0, env.state(0), 0.0);
  EXPECT_NE(first, wound);
  EXPECT_EQ(first, again);
}

// With sensor noise the PID flies on what it observes, as a policy does: a roll bias in the
// observation changes its command, and equals its command for the true state rolled by the bias.
TEST(PidControllerTest, WithSensorNoiseItActsOnTheObservation) {
  config::SimConfig sim = PaperConfig().sim();
  auto* s = sim.mutable_disturbances()->mutable_sensor_noise();
  s->set_position_noise_m(0);
  s->set_position_bias_m(0);
  s->set_velocity_noise_m_s(0);
  s->set_velocity_bias_m_s(0);
  s->set_attitude_noise_rad(0);
  s->set_attitude_bias_rad(0.1);
  s->set_rate_noise_rad_s(0);
  s->set_rate_bias_rad_s(0);
  s->set_delay_steps(0);
  const sim::SimParams p = sim::MakeParams(sim);
  sim::BatchEnv env(
      p, {.num_envs = 1, .seed = 4, .auto_reset = false, .initial = sim::InitialMode::kLevel});
  const double roll_bias = env.draw(0).obs_bias[5];
  ASSERT_GT(std::abs(roll_bias), 0.01);
  PidController pid(p, PidGains{}, 1), reference(p, PidGains{}, 1);
  double a[4];
  pid.Act(env, a);
  sim::State<double> x = env.state(0);
  const double* o = env.observations();
  const std::array<double, 4> q = sim::QuaternionFromEuler(o[5], o[6], o[7]);
  for (int k = 0; k < 4; ++k) x[sim::kQw + k] = q[k];
  EXPECT_NEAR(o[5], roll_bias, 1e-12);  // level start: the observed roll is the bias
  const auto expected = reference.ActOne(0, x, 0.0);
  const auto truth = PidController(p, PidGains{}, 1).ActOne(0, env.state(0), 0.0);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(a[k], expected[k]);
  EXPECT_NE(expected, truth);
}

TEST(ScheduledTest, PiecewiseLinearInTilt) {
  const Scheduled s{{1.0, 2.0, 4.0, 8.0}};
  EXPECT_DOUBLE_EQ(s.At(0.0), 1.0);
  EXPECT_DOUBLE_EQ(s.At(15.0 * kDeg), 1.5);
  EXPECT_DOUBLE_EQ(s.At(60.0 * kDeg), 4.0);
  EXPECT_DOUBLE_EQ(s.At(75.0 * kDeg), 6.0);
  EXPECT_DOUBLE_EQ(s.At(90.0 * kDeg), 8.0);
  EXPECT_DOUBLE_EQ(s.At(2.0), 8.0);  // clamped beyond pi/2
}

}  // namespace
}  // namespace truav::control
