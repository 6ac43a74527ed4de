// The batched environment: observation, termination vs truncation, determinism, batching.
#include "common/sim/batch_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

using testing::PaperConfig;
using testing::PaperParams;

std::vector<double> Actions(int n, double value) {
  return std::vector<double>(static_cast<size_t>(n) * kActDim, value);
}

TEST(BatchEnv, ResetDrawsFromTable2Ranges) {
  const SimParams p = PaperParams();
  BatchEnv env(p, {.num_envs = 500, .seed = 3});
  double max_angle = 0, max_y = 0, max_dz = 0;
  for (int i = 0; i < env.num_envs(); ++i) {
    const Snapshot s = env.snapshot(i);
    for (int k = 0; k < 3; ++k) {
      max_angle = std::max(max_angle, std::abs(s.euler_rad[k]));
      EXPECT_LE(std::abs(s.velocity_W[k]), 1.0 + 1e-12);
    }
    max_y = std::max(max_y, std::abs(s.position_W.y()));
    max_dz = std::max(max_dz, std::abs(s.position_W.z() - 5.0));
    EXPECT_EQ(s.position_W.x(), 0.0);
    EXPECT_EQ(s.rates_B.norm(), 0.0);
  }
  const double deg30 = 30 * kPi / 180;
  EXPECT_LE(max_angle, deg30 + 1e-12);
  EXPECT_GT(max_angle, 0.95 * deg30);  // the range is used, not a corner of it
  EXPECT_LE(max_y, 1.0);
  EXPECT_GT(max_y, 0.95);
  EXPECT_LE(max_dz, 1.0);
  EXPECT_GT(max_dz, 0.95);
}

TEST(BatchEnv, ObservationIsEq10) {
  const SimParams p = PaperParams();
  BatchEnv env(p, {.num_envs = 2, .seed = 5});
  StepResult r;
  const auto a = Actions(2, 0.2);
  for (int t = 0; t < 25; ++t) env.Step(a.data(), &r);
  const Snapshot s = env.snapshot(1);
  const double* o = env.observations() + kObsDim;
  const double expected[kObsDim] = {s.position_W.y(), s.position_W.z(), s.velocity_B.x(),
                                    s.velocity_B.y(), s.velocity_B.z(), s.euler_rad.x(),
                                    s.euler_rad.y(),  s.euler_rad.z(),  s.rates_B.x(),
                                    s.rates_B.y(),    s.rates_B.z(),    s.tilt_rad};
  for (int k = 0; k < kObsDim; ++k) EXPECT_DOUBLE_EQ(o[k], expected[k]) << k;
  EXPECT_NEAR(s.tilt_rad, 0.125 * kPi * 25 * 0.02, 1e-12);
}

TEST(BatchEnv, FreeFallEndsInGroundContactOnTime) {
  config::SimConfig sim = PaperConfig().sim();
  sim.mutable_aero()->set_air_density_kg_m3(0);  // no aerodynamics: a point falling
  sim.mutable_motors()->set_time_constant_s(0);  // motors off at once
  const SimParams p = MakeParams(sim);
  BatchEnv env(p, {.num_envs = 1, .seed = 1, .auto_reset = false, .initial = InitialMode::kLevel});
  StepResult r;
  const auto a = Actions(1, -1.0);
  int steps = 0;
  while (env.active(0) && steps < 300) {
    env.Step(a.data(), &r);
    ++steps;
  }
  EXPECT_TRUE(r.terminated[0]);
  EXPECT_FALSE(r.truncated[0]);
  // z = 5 - g t^2 / 2 reaches 0 at t = 1.0096 s: the step that ends at 1.02 s.
  EXPECT_EQ(steps, 51);
  EXPECT_LE(r.final_obs[1], 0.0);
  EXPECT_NEAR(r.final_obs[1], 5.0 - 0.5 * 9.81 * 1.02 * 1.02, 1e-9);
}

TEST(BatchEnv, LeavingTheAttitudeBoundsTerminates) {
  const SimParams p = PaperParams();
  BatchEnv env(p, {.num_envs = 1, .seed = 1, .auto_reset = false, .initial = InitialMode::kLevel});
  StepResult r;
  const double a[4] = {1.0, -1.0, -1.0, 1.0};  // full roll moment
  int steps = 0;
  while (env.active(0) && steps < 300) {
    env.Step(a, &r);
    ++steps;
  }
  EXPECT_TRUE(r.terminated[0]);
  EXPECT_FALSE(r.truncated[0]);
  EXPECT_LT(steps, 100);
  EXPECT_GT(r.final_obs[1], 0.0);  // still in the air: the attitude bound ended it
}

// Each termination bound on its own: the other bounds are widened out of reach, one is set where
// a simple manoeuvre from level hover crosses it, and the episode must end there, with the
// observation it ended on past that bound.
TEST(BatchEnv, EachTerminationBoundEndsTheEpisodeOnItsOwn) {
  struct Case {
    const char* name;
    std::function<void(config::Bounds*)> narrow;
    std::array<double, 4> action;
    std::function<bool(const double* obs)> crossed;
  };
  const double hover = 2 * 0.83 - 1;  // about hover throttle (docs/model.md: 1.2 W)
  const std::vector<Case> cases = {
      {"z_max",
       [](config::Bounds* b) { b->set_z_max_m(5.3); },
       {1, 1, 1, 1},
       [](const double* o) { return o[1] > 5.3; }},
      {"z_min",
       [](config::Bounds* b) { b->set_z_min_m(4.7); },
       {-1, -1, -1, -1},
       [](const double* o) { return o[1] <= 4.7; }},
      {"|y|",
       [](config::Bounds* b) { b->set_y_max_abs_m(0.05); },
       {hover + 0.03, hover - 0.03, hover - 0.03, hover + 0.03},
       [](const double* o) { return std::abs(o[0]) > 0.05; }},
      {"body rate",
       [](config::Bounds* b) { b->set_body_rate_max_rad_s(0.5); },
       {1, -1, -1, 1},
       [](const double* o) { return std::abs(o[8]) > 0.5; }},
      {"roll/pitch",
       [](config::Bounds* b) { b->set_roll_pitch_max_abs_rad(0.2); },
       {1, -1, -1, 1},
       [](const double* o) { return std::abs(o[5]) > 0.2; }},
  };
  for (const Case& c : cases) {
    SimParams p = PaperParams();
    config::Bounds* b = p.episode.mutable_bounds();
    b->set_z_min_m(-1e3);
    b->set_z_max_m(1e3);
    b->set_y_max_abs_m(1e3);
    b->set_body_rate_max_rad_s(1e3);
    b->set_roll_pitch_max_abs_rad(1.5);
    c.narrow(b);
    BatchEnv env(p,
                 {.num_envs = 1, .seed = 1, .auto_reset = false, .initial = InitialMode::kLevel});
    StepResult r;
    int steps = 0;
    while (env.active(0) && steps < p.step_limit) {
      env.Step(c.action.data(), &r);
      ++steps;
    }
    EXPECT_TRUE(r.terminated[0]) << c.name << " bound never ended the episode";
    EXPECT_LT(steps, p.step_limit) << c.name;
    EXPECT_TRUE(c.crossed(r.final_obs.data())) << c.name << ": ended without crossing it";
    if (std::string(c.name) != "roll/pitch") {  // not ended by the widened attitude bound
      EXPECT_LT(std::abs(r.final_obs[5]), 1.5) << c.name;
      EXPECT_LT(std::abs(r.final_obs[6]), 1.5) << c.name;
    }
  }
}

TEST(BatchEnv, SurvivingMaxStepsIsTruncationNotTermination) {
  config::SimConfig sim = PaperConfig().sim();
  sim.mutable_episode()->set_max_steps(20);  // hover actions stay in bounds for 0.4 s
  const SimParams p = MakeParams(sim);
  BatchEnv env(p, {.num_envs = 3, .seed = 1, .initial = InitialMode::kLevel});
  StepResult r;
  const auto a = Actions(3, p.hover_action());
  for (int t = 0; t < 19; ++t) {
    env.Step(a.data(), &r);
    for (int i = 0; i < 3; ++i) ASSERT_FALSE(r.terminated[i] || r.truncated[i]) << t;
  }
  env.Step(a.data(), &r);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r.truncated[i]);
    EXPECT_FALSE(r.terminated[i]);
    EXPECT_NEAR(r.final_obs[i * kObsDim + kObsDim - 1], 0.125 * kPi * 0.4, 1e-12);
  }
  // Auto-reset: the next observation is the new episode's first (tilt 0, level start).
  EXPECT_EQ(env.observations()[kObsDim - 1], 0.0);
  EXPECT_EQ(env.snapshot(0).step, 0);
  EXPECT_EQ(env.episode_id(0), 3u);
}

TEST(BatchEnv, SameSeedGivesBitIdenticalEpisodes) {
  const SimParams p = PaperParams();
  auto run = [&](uint64_t seed) {
    BatchEnv env(p, {.num_envs = 40, .seed = seed});
    StepResult r;
    std::vector<double> trace;
    std::vector<double> a(40 * kActDim);
    for (int t = 0; t < 300; ++t) {
      for (size_t k = 0; k < a.size(); ++k) a[k] = std::sin(0.1 * t + static_cast<double>(k));
      env.Step(a.data(), &r);
      trace.insert(trace.end(), r.reward.begin(), r.reward.end());
      trace.insert(trace.end(), env.observations(), env.observations() + 40 * kObsDim);
    }
    return trace;
  };
  const auto a = run(11), b = run(11), c = run(12);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(BatchEnv, InstancesAreIndependentOfBatchSizeAndLane) {
  // Episode 5 run alone (as instance 0 of a batch of 1, via Reset) equals episode 5 run as
  // instance 5 of a batch of 37.
  const SimParams p = PaperParams();
  BatchEnv big(p, {.num_envs = 37, .seed = 9, .auto_reset = false});
  BatchEnv one(p, {.num_envs = 1, .seed = 9, .auto_reset = false});
  one.Reset(0, 5);
  StepResult rb, r1;
  auto ab = Actions(37, 0.3);
  auto a1 = Actions(1, 0.3);
  for (int t = 0; t < 100; ++t) {
    big.Step(ab.data(), &rb);
    one.Step(a1.data(), &r1);
    ASSERT_EQ(rb.reward[5], r1.reward[0]) << t;
  }
  EXPECT_EQ(big.state(5), one.state(0));
}

TEST(BatchEnv, ActionsAreClippedAndMappedToThrust) {
  const SimParams p = PaperParams();
  config::SimConfig sim = PaperConfig().sim();
  sim.mutable_motors()->set_time_constant_s(0);  // thrust follows the command at once
  const SimParams instant = MakeParams(sim);
  BatchEnv env(instant, {.num_envs = 1, .seed = 1, .initial = InitialMode::kLevel});
  StepResult r;
  const double a[4] = {5.0, -7.0, 0.0, 0.5};
  env.Step(a, &r);
  const Snapshot s = env.snapshot(0);
  EXPECT_DOUBLE_EQ(s.thrust_n[0], p.max_thrust_n);
  EXPECT_DOUBLE_EQ(s.thrust_n[1], 0.0);
  EXPECT_DOUBLE_EQ(s.thrust_n[2], 0.5 * p.max_thrust_n);
  EXPECT_DOUBLE_EQ(s.thrust_n[3], 0.75 * p.max_thrust_n);
  EXPECT_DOUBLE_EQ(s.action[0], 1.0);
  EXPECT_DOUBLE_EQ(s.action[1], -1.0);
  EXPECT_NEAR(p.max_thrust_n, 0.3 * 2.0 * 9.81, 1e-12);
}

TEST(BatchEnv, NonFiniteActionTerminatesInsteadOfPoisoningTheBatch) {
  const SimParams p = PaperParams();
  BatchEnv env(p, {.num_envs = 2, .seed = 1, .auto_reset = false});
  StepResult r;
  double a[8] = {NAN, 0, 0, 0, 0.5, 0.5, 0.5, 0.5};
  env.Step(a, &r);
  EXPECT_TRUE(r.terminated[0]);
  EXPECT_EQ(r.reward[0], 0.0);
  EXPECT_FALSE(r.terminated[1]);
  EXPECT_TRUE(std::isfinite(r.reward[1]));
}

TEST(BatchEnv, ScenarioKnobsScaleMassAndWheelbaseButNotMotors) {
  const SimParams base = PaperParams();
  const SimParams s = PaperParams({.mass_scale = 1.2, .wheelbase_scale = 0.8});
  EXPECT_DOUBLE_EQ(s.mass_kg, 2.4);
  EXPECT_DOUBLE_EQ(s.lx_m, 0.2);
  EXPECT_DOUBLE_EQ(s.ly_m, 0.24);
  EXPECT_DOUBLE_EQ(s.max_thrust_n, base.max_thrust_n);
  const SimParams q = PaperParams({.tilt_schedule = config::TILT_QUADRATIC});
  EXPECT_EQ(q.tilt_schedule, config::TILT_QUADRATIC);
}

// What the environment passes to Eq. 11: one step from a level start, every term recomputed by
// hand from the state after the step and the action, with the throttle u = (a + 1) / 2 in the
// energy and jitter terms and the hover throttle as the "previous action" of the first step.
TEST(BatchEnv, StepRewardTermsAreEq11OfTheStateAndTheThrottle) {
  const SimParams p = MakeParams(PaperConfig().sim());
  BatchEnv env(p, {.num_envs = 1, .seed = 3, .initial = InitialMode::kLevel});
  const double a[kActDim] = {0.9, 0.3, -0.2, 0.5};
  StepResult r;
  env.Step(a, &r);
  const Snapshot s = env.snapshot(0);
  const config::Reward& c = PaperConfig().sim().reward();
  const double dy = s.position_W.y(), dz = s.position_W.z() - 5.0;
  const double f = 1.0 + 0.5 * s.tilt_rad / kPi;
  const double hover_u = (p.hover_action() + 1) / 2;
  double u2 = 0, du2 = 0;
  for (double ai : a) {
    const double u = (ai + 1) / 2;
    u2 += u * u;
    du2 += (u - hover_u) * (u - hover_u);
  }
  const double* t = r.reward_terms.data();
  EXPECT_DOUBLE_EQ(t[kRewardSurvival], 0.1);
  EXPECT_NEAR(t[kRewardPosition], c.c_p() * (dy * dy + dz * dz), 1e-15);
  EXPECT_NEAR(t[kRewardForward], c.c_vx() * std::min(s.velocity_W.x(), 10.0), 1e-15);
  EXPECT_NEAR(
      t[kRewardVelocityYZ],
      c.c_vyz() * (s.velocity_W.y() * s.velocity_W.y() + s.velocity_W.z() * s.velocity_W.z()),
      1e-15);
  EXPECT_NEAR(t[kRewardAttitude], f * c.c_psi() * s.euler_rad.squaredNorm(), 1e-15);
  EXPECT_NEAR(t[kRewardRates], c.c_omega() * s.rates_B.squaredNorm(), 1e-15);
  EXPECT_NEAR(t[kRewardAction], c.c_a() * u2, 1e-15);
  EXPECT_NEAR(t[kRewardActionChange], c.c_da() * du2, 1e-15);
  double total = 0;
  for (int k = 0; k < kRewardTerms; ++k) total += t[k];
  EXPECT_NEAR(r.reward[0], total, 1e-15);
}

// The jitter term's previous action: the hover throttle at an episode's first step (also after a
// reset), the last clipped action after that.
TEST(BatchEnv, ActionChangeIsAgainstHoverFirstThenAgainstTheLastClippedAction) {
  const SimParams p = MakeParams(PaperConfig().sim());
  const config::Reward& c = PaperConfig().sim().reward();
  BatchEnv env(p, {.num_envs = 1, .seed = 5, .initial = InitialMode::kLevel});
  const double hover_u = (p.hover_action() + 1) / 2;
  auto change = [](const double* from_u, const double* to_a) {
    double sum = 0;
    for (int m = 0; m < kActDim; ++m) {
      const double u = (std::clamp(to_a[m], -1.0, 1.0) + 1) / 2;
      sum += (u - from_u[m]) * (u - from_u[m]);
    }
    return sum;
  };
  const double hover[kActDim] = {hover_u, hover_u, hover_u, hover_u};
  const double a[kActDim] = {0.2, -0.1, 0.4, 0.0};
  const double b[kActDim] = {1.7, -0.3, 0.1, -2.0};  // two out of range: clipped to +-1
  StepResult r;
  env.Step(a, &r);
  EXPECT_NEAR(r.reward_terms[kRewardActionChange], c.c_da() * change(hover, a), 1e-15);
  env.Step(b, &r);
  const double a_u[kActDim] = {0.6, 0.45, 0.7, 0.5};
  EXPECT_NEAR(r.reward_terms[kRewardActionChange], c.c_da() * change(a_u, b), 1e-15);
  double b_u2 = 0;
  for (double bi : b) b_u2 += std::pow((std::clamp(bi, -1.0, 1.0) + 1) / 2, 2);
  EXPECT_NEAR(r.reward_terms[kRewardAction], c.c_a() * b_u2, 1e-15);
  env.Reset(0, 99);
  env.Step(a, &r);
  EXPECT_NEAR(r.reward_terms[kRewardActionChange], c.c_da() * change(hover, a), 1e-15);
}

}  // namespace
}  // namespace truav::sim

namespace truav::sim {
namespace {

// An instance's state copied onto another instance of another env (a different batch size, so a
// different lane) continues the same flight: after more steps the two are the same bits, reward
// included (its jitter term reads the previous action).
TEST(BatchEnv, CopiedInstanceStateContinuesTheSameFlight) {
  const SimParams p = testing::PaperParams();
  BatchEnv a(p, {.num_envs = 3, .seed = 7, .auto_reset = false});
  BatchEnv b(p, {.num_envs = 11, .seed = 99, .auto_reset = false});
  StepResult ra, rb;
  std::vector<double> act_a(3 * kActDim), act_b(11 * kActDim);
  auto pattern = [](int t, int m) { return 0.6 + 0.3 * std::sin(0.7 * t + m); };
  for (int t = 0; t < 37; ++t) {
    for (int m = 0; m < kActDim; ++m) act_a[2 * kActDim + m] = pattern(t, m);
    a.Step(act_a.data(), &ra);
  }
  b.SetInstanceState(9, a.instance_state(2));
  EXPECT_EQ(b.snapshot(9).step, 37);
  EXPECT_EQ(b.snapshot(9).tilt_rad, a.snapshot(2).tilt_rad);
  for (int t = 37; t < 60; ++t) {
    for (int m = 0; m < kActDim; ++m) {
      act_a[2 * kActDim + m] = pattern(t, m);
      act_b[9 * kActDim + m] = pattern(t, m);
    }
    a.Step(act_a.data(), &ra);
    b.Step(act_b.data(), &rb);
    ASSERT_EQ(ra.reward[2], rb.reward[9]) << "step " << t;
  }
  EXPECT_EQ(a.state(2), b.state(9));
  EXPECT_EQ(0, std::memcmp(a.observations() + 2 * kObsDim, b.observations() + 9 * kObsDim,
                           kObsDim * sizeof(double)));
}

// A finished (frozen) instance is active again once a state is set on it.
TEST(BatchEnv, SettingAStateReactivatesAFrozenInstance) {
  const SimParams p = testing::PaperParams();
  BatchEnv env(p, {.num_envs = 1, .seed = 1, .auto_reset = false});
  const InstanceState start = env.instance_state(0);
  StepResult r;
  const auto zero = Actions(1, -1.0);  // motors off: it falls
  while (env.active(0)) env.Step(zero.data(), &r);
  EXPECT_TRUE(r.terminated[0]);
  env.SetInstanceState(0, start);
  EXPECT_TRUE(env.active(0));
  EXPECT_EQ(env.state(0), start.x);
  EXPECT_EQ(env.snapshot(0).step, 0);
}

}  // namespace
}  // namespace truav::sim
