// The environment against the specification with hand values: the observation of Eq. 10 on a
// hand-built state and after ResetAll, Table 2's initial ranges axis by axis, and the wiring of
// the transition-success term (paid at the step that ends the transition, judged on the state
// after it).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/random/episode_rng.h"
#include "common/sim/batch_env.h"
#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

using testing::kDeg;
using testing::PaperConfig;
using testing::PaperParams;

// Yaw 90 deg, pitch 20 deg (nose down), roll 0, flying at v_W = (3, 1, -0.5) m/s, at (x, y, z) =
// (7, -0.4, 5.3) m, body rates (0.1, -0.2, 0.3) rad/s, tilt 0.6 rad. By hand:
//   q_WB = q_z(90 deg) q_y(20 deg) = (cos 45 cos 10, -sin 45 sin 10, cos 45 sin 10, sin 45 cos 10)
//   v_B = R_y(20)^T R_z(90)^T v_W = R_y(20)^T (1, -3, -0.5)
//       = (cos 20 + 0.5 sin 20, -3, sin 20 - 0.5 cos 20) = (1.1107, -3, -0.1278) m/s.
TEST(Observation, AHandBuiltStateGivesEq10) {
  State<double> x{};
  x[kPx] = 7.0, x[kPy] = -0.4, x[kPz] = 5.3;
  x[kQw] = 0.696364240320019, x[kQx] = -0.12278780396897282, x[kQy] = 0.12278780396897285,
  x[kQz] = 0.6963642403200189;
  x[kVx] = 1.1107026924487429, x[kVy] = -3.0, x[kVz] = -0.1278261670672855;
  x[kWx] = 0.1, x[kWy] = -0.2, x[kWz] = 0.3;
  for (int m = 0; m < 4; ++m) x[kT1 + m] = 4.0;
  const std::array<double, kObsDim> o = Observe(x, 0.6);
  // (y, z, u, v, w, roll, pitch, yaw, p, q, r, i_t)
  const double expected[kObsDim] = {-0.4,
                                    5.3,
                                    1.1107026924487429,
                                    -3.0,
                                    -0.1278261670672855,
                                    0.0,
                                    0.3490658503988659,
                                    1.5707963267948966,
                                    0.1,
                                    -0.2,
                                    0.3,
                                    0.6};
  for (int k = 0; k < kObsDim; ++k) EXPECT_NEAR(o[k], expected[k], 1e-12) << "component " << k;
}

// R_WB of ZYX Euler angles, written out (docs/model.md: R = Rz(yaw) Ry(pitch) Rx(roll)).
std::array<double, 9> Zyx(double roll, double pitch, double yaw) {
  const double cf = std::cos(roll), sf = std::sin(roll), ct = std::cos(pitch), st = std::sin(pitch),
               cp = std::cos(yaw), sp = std::sin(yaw);
  return {cp * ct,
          cp * st * sf - sp * cf,
          cp * st * cf + sp * sf,
          sp * ct,
          sp * st * sf + cp * cf,
          sp * st * cf - cp * sf,
          -st,
          ct * sf,
          ct * cf};
}

// The first observation of instance i after ResetAll is that of episode i's draw: Table 2's
// roll, pitch, yaw, world velocity (x, y, z), y and z offsets, uniform in their ranges from the
// episode's initial-state stream in that order; the observation carries the velocity in B
// (R^T v_W), zero body rates and zero tilt.
TEST(Observation, TheFirstObservationAfterResetAllIsTheEpisodesDrawInB) {
  const SimParams p = PaperParams();
  BatchEnv env(p, {.num_envs = 9, .seed = 21});
  StepResult r;
  const std::vector<double> a(9 * kActDim, 0.3);
  for (int t = 0; t < 7; ++t) env.Step(a.data(), &r);  // somewhere else first
  env.ResetAll();
  for (int i = 0; i < 9; ++i) {
    random::EpisodeRng rng(21, static_cast<uint64_t>(i), kStreamInitialState);
    const double roll = 30 * kDeg * rng.UniformSym(), pitch = 30 * kDeg * rng.UniformSym(),
                 yaw = 30 * kDeg * rng.UniformSym();
    double v_W[3];
    for (double& v : v_W) v = 1.0 * rng.UniformSym();
    const double y = 1.0 * rng.UniformSym(), z = 5.0 + 1.0 * rng.UniformSym();
    const std::array<double, 9> R = Zyx(roll, pitch, yaw);
    double v_B[3];
    for (int c = 0; c < 3; ++c) v_B[c] = R[c] * v_W[0] + R[3 + c] * v_W[1] + R[6 + c] * v_W[2];
    const double expected[kObsDim] = {y,     z,   v_B[0], v_B[1], v_B[2], roll,
                                      pitch, yaw, 0.0,    0.0,    0.0,    0.0};
    const double* o = env.observations() + static_cast<size_t>(i) * kObsDim;
    for (int k = 0; k < kObsDim; ++k) {
      EXPECT_NEAR(o[k], expected[k], 1e-12) << "instance " << i << " component " << k;
    }
    EXPECT_EQ(env.episode_id(i), static_cast<uint64_t>(i));
  }
}

// Table 2: each Euler angle in +-30 deg, each world velocity axis in +-1 m/s, y in +-1 m and z
// in 5 +- 1 m, each drawn on its own: over 4000 episodes every one reaches near both ends of its
// range and has a mean near the range's centre (uniform: standard error range / sqrt(3 n) =
// 0.9 % of the half-range; the bound is 4.4 of them).
TEST(InitialState, EveryTable2QuantityCoversItsOwnRange) {
  const SimParams p = PaperParams();
  const int n = 4000;
  BatchEnv env(p, {.num_envs = n, .seed = 17});
  const char* names[8] = {"roll", "pitch", "yaw", "vx_W", "vy_W", "vz_W", "y", "z"};
  const double centre[8] = {0, 0, 0, 0, 0, 0, 0, 5.0};
  const double half[8] = {30 * kDeg, 30 * kDeg, 30 * kDeg, 1, 1, 1, 1, 1};
  double lo[8], hi[8], sum[8] = {};
  std::fill_n(lo, 8, INFINITY);
  std::fill_n(hi, 8, -INFINITY);
  for (int i = 0; i < n; ++i) {
    const Snapshot s = env.snapshot(i);
    const double v[8] = {s.euler_rad.x(),  s.euler_rad.y(),  s.euler_rad.z(),  s.velocity_W.x(),
                         s.velocity_W.y(), s.velocity_W.z(), s.position_W.y(), s.position_W.z()};
    for (int k = 0; k < 8; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
      sum[k] += v[k];
    }
    EXPECT_EQ(s.position_W.x(), 0.0);
    EXPECT_EQ(s.rates_B.norm(), 0.0);
  }
  for (int k = 0; k < 8; ++k) {
    const double a = half[k];
    EXPECT_GE(lo[k], centre[k] - a - 1e-12) << names[k];
    EXPECT_LE(hi[k], centre[k] + a + 1e-12) << names[k];
    EXPECT_LT(lo[k], centre[k] - 0.99 * a) << names[k] << ": the low end is not reached";
    EXPECT_GT(hi[k], centre[k] + 0.99 * a) << names[k] << ": the high end is not reached";
    EXPECT_NEAR(sum[k] / n, centre[k], 0.04 * a) << names[k] << ": the mean is off centre";
  }
}

// The default config's reward with a transition-success bonus of 3, success bounds that a
// surviving vehicle meets or misses by its speed alone, termination bounds out of reach, and an
// episode that goes on past the transition's end (step 200) to 260 steps.
SimParams TransitionSuccessParams(double speed_min_m_s) {
  config::SimConfig sim = PaperConfig().sim();
  sim.mutable_reward()->set_variant(config::REWARD_TRUAV);
  sim.mutable_reward()->set_k_transition_success(3.0);
  config::Success* s = sim.mutable_success();
  s->set_euler_max_abs_rad(10.0);
  s->set_z_max_dev_m(1e6);
  s->set_y_max_abs_m(1e6);
  s->set_speed_min_m_s(speed_min_m_s);
  config::Bounds* b = sim.mutable_episode()->mutable_bounds();
  b->set_z_min_m(-1e6);
  b->set_z_max_m(1e6);
  b->set_y_max_abs_m(1e6);
  b->set_roll_pitch_max_abs_rad(10.0);
  b->set_body_rate_max_rad_s(1e6);
  SimParams p = MakeParams(sim);
  p.step_limit = 260;
  return p;
}

// The term is paid once, at the 200th step of each episode (the end of the transition), when the
// state after that step meets sim.success, and never at another step or when it misses.
TEST(TransitionSuccess, TheEnvironmentPaysItAtTheTransitionsLastStepOnTheStateAfterIt) {
  for (const bool meets : {true, false}) {
    const SimParams p = TransitionSuccessParams(meets ? -1e6 : 1e6);
    ASSERT_EQ(p.episode.max_steps(), 200);
    BatchEnv env(p, {.num_envs = 3, .seed = 4, .auto_reset = false});
    StepResult r;
    const std::vector<double> a(3 * kActDim, p.hover_action());
    int paid = 0;
    for (int t = 1; t <= 260; ++t) {
      env.Step(a.data(), &r);
      for (int i = 0; i < 3; ++i) {
        ASSERT_FALSE(r.terminated[i]) << "step " << t;
        const double bonus = r.reward_terms[i * kRewardTerms + kRewardTransitionSuccess];
        const double expected = meets && t == 200 ? 3.0 : 0.0;
        EXPECT_EQ(bonus, expected) << "instance " << i << " step " << t;
        paid += bonus != 0;
      }
    }
    EXPECT_EQ(paid, meets ? 3 : 0);
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(env.active(i)) << "the episode ends at 260 steps";
  }
}

}  // namespace
}  // namespace truav::sim
