// RK4: order of convergence, and the accuracy of the default substep count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/sim/batch_env.h"
#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

using testing::PaperConfig;

// A moving, rotating state with the motors away from their commands, aerodynamics active.
State<double> Busy() {
  State<double> x{};
  const auto q = QuaternionFromEuler(0.2, -0.1, 0.3);
  x = {0, 0.5, 5, 6, 0.5, -0.8, q[0], q[1], q[2], q[3], 0.6, -0.4, 0.3, 3, 4, 5, 6};
  return x;
}

State<double> Integrate(const SimParams& p, double t_end, int steps) {
  State<double> x = Busy();
  const double tilt = 0.6;
  StageTilt<double> st{{std::sin(tilt), std::sin(tilt), std::sin(tilt)},
                       {std::cos(tilt), std::cos(tilt), std::cos(tilt)}};
  const std::array<double, 4> cmd = {4.0, 4.5, 5.5, 5.0};
  for (int k = 0; k < steps; ++k) Rk4Step(p, x, cmd, t_end / steps, st);
  return x;
}

double StateError(const State<double>& a, const State<double>& b) {
  double e = 0;
  for (int k = 0; k < kStateSize; ++k) e = std::max(e, std::abs(a[k] - b[k]));
  return e;
}

TEST(Rk4, ConvergesWithOrderFour) {
  const SimParams p = testing::PaperParams();
  const double t_end = 0.4;
  const State<double> ref = Integrate(p, t_end, 4096);
  const double e1 = StateError(Integrate(p, t_end, 10), ref);
  const double e2 = StateError(Integrate(p, t_end, 20), ref);
  const double e3 = StateError(Integrate(p, t_end, 40), ref);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_GT(order12, 3.5) << e1 << " " << e2;
  EXPECT_LT(order12, 4.6);
  EXPECT_GT(order23, 3.5) << e2 << " " << e3;
  EXPECT_LT(order23, 4.6);
}

// 200 control steps of the batched environment with a varying throttle pattern from Table 2's
// random initial states; returns the final positions.
std::vector<Eigen::Vector3d> Fly(int substeps, int num_envs) {
  config::SimConfig sim = PaperConfig().sim();
  sim.mutable_integration()->set_substeps(substeps);
  // Bounds wide open so every instance flies all 200 steps.
  auto* b = sim.mutable_episode()->mutable_bounds();
  b->set_z_min_m(-1e9);
  b->set_z_max_m(1e9);
  b->set_y_max_abs_m(1e9);
  b->set_roll_pitch_max_abs_rad(1e9);
  b->set_body_rate_max_rad_s(1e9);
  const SimParams p = MakeParams(sim);
  BatchEnv env(p, {.num_envs = num_envs, .seed = 7, .auto_reset = false});
  StepResult r;
  std::vector<double> a(static_cast<size_t>(num_envs) * kActDim);
  for (int t = 0; t < p.step_limit; ++t) {
    for (int i = 0; i < num_envs; ++i) {
      for (int m = 0; m < kActDim; ++m) {
        a[i * kActDim + m] = p.hover_action() + 0.3 * std::sin(0.05 * t * (m + 1) + i);
      }
    }
    env.Step(a.data(), &r);
  }
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < num_envs; ++i) {
    EXPECT_EQ(env.snapshot(i).step, p.step_limit);
    out.push_back(env.snapshot(i).position_W);
  }
  return out;
}

TEST(Rk4, DefaultSubstepsKeepPositionErrorBelowOneMillimetreOver200Steps) {
  const int n = PaperConfig().sim().integration().substeps();
  const auto coarse = Fly(n, 16);
  const auto fine = Fly(10 * n, 16);
  double worst = 0;
  for (size_t i = 0; i < coarse.size(); ++i) worst = std::max(worst, (coarse[i] - fine[i]).norm());
  RecordProperty("worst_position_error_m", std::to_string(worst));
  std::printf("substeps %d: worst position error after 200 steps %.3g m\n", n, worst);
  EXPECT_LT(worst, 1e-3) << "substeps " << n;
}

}  // namespace
}  // namespace truav::sim
