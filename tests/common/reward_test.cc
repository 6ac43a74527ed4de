// Eq. 11, term by term, on a hand-computed state.
#include "common/sim/reward.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

RewardInput<double> HandState() {
  RewardInput<double> in;
  in.y = 0.5;
  in.z = 4.0;      // dz = -1
  in.vx_W = 12.0;  // above v_max = 10: clamped
  in.vy_W = 1.0;
  in.vz_W = -2.0;
  in.euler = {0.1, -0.2, 0.3};
  in.p = 1.0;
  in.q = 2.0;
  in.r = -2.0;
  in.tilt = kPi / 2;
  in.action = {0.5, -0.5, 1.0, 0.0};
  in.prev_action = {0.0, -0.5, 0.5, 0.5};
  in.transition_end = 0;
  return in;
}

const config::Success& Success() { return testing::PaperConfig().sim().success(); }

TEST(Reward, ProposedTermsMatchHandComputation) {
  const config::SimConfig& sim = testing::PaperConfig().sim();
  const auto t = RewardTerms(sim.reward(), sim.episode().target(), sim.success(), HandState());
  EXPECT_DOUBLE_EQ(t[kRewardSurvival], 0.1);
  EXPECT_DOUBLE_EQ(t[kRewardPosition], -0.002 * (0.25 + 1.0));
  EXPECT_DOUBLE_EQ(t[kRewardForward], 0.0009 * 10.0);
  EXPECT_DOUBLE_EQ(t[kRewardVelocityYZ], -0.0003 * (1.0 + 4.0));
  // f(pi/2) = 1 + 0.5 (pi/2) / pi = 1.25
  EXPECT_DOUBLE_EQ(t[kRewardAttitude], 1.25 * -0.067 * (0.01 + 0.04 + 0.09));
  EXPECT_DOUBLE_EQ(t[kRewardRates], -0.0002 * (1.0 + 4.0 + 4.0));
  // Throttles u = (a + 1) / 2: (0.75, 0.25, 1, 0.5) after (0.5, 0.25, 0.75, 0.75).
  EXPECT_DOUBLE_EQ(t[kRewardAction], -0.0002 * (0.5625 + 0.0625 + 1.0 + 0.25));
  EXPECT_DOUBLE_EQ(t[kRewardActionChange], -0.00002 * (0.0625 + 0.0 + 0.0625 + 0.0625));
  // The hold terms belong to REWARD_TRUAV only.
  EXPECT_EQ(t[kRewardPositionHold], 0.0);
  EXPECT_EQ(t[kRewardSpeedHold], 0.0);
  EXPECT_EQ(t[kRewardAttitudeHold], 0.0);
  EXPECT_EQ(t[kRewardTransitionSuccess], 0.0);
}

TEST(Reward, EnergyTermIsZeroAtZeroThrustAndFullAtFullThrust) {
  const config::SimConfig& sim = testing::PaperConfig().sim();
  RewardInput<double> in = HandState();
  in.action = {-1, -1, -1, -1};
  in.prev_action = {-1, -1, -1, -1};
  auto t = RewardTerms(sim.reward(), sim.episode().target(), sim.success(), in);
  EXPECT_EQ(t[kRewardAction], 0.0);
  EXPECT_EQ(t[kRewardActionChange], 0.0);
  in.action = {1, 1, 1, 1};  // from no thrust to full thrust: every throttle changes by 1
  t = RewardTerms(sim.reward(), sim.episode().target(), sim.success(), in);
  EXPECT_DOUBLE_EQ(t[kRewardAction], -0.0002 * 4);
  EXPECT_DOUBLE_EQ(t[kRewardActionChange], -0.00002 * 4);
}

config::Reward TruavReward() {
  config::Reward r = testing::PaperConfig().sim().reward();
  r.set_variant(config::REWARD_TRUAV);
  r.set_k_position(0.05);
  r.set_position_scale_m(0.5);
  r.set_k_speed(0.03);
  r.set_speed_scale_m_s(2.0);
  r.set_k_attitude(0.04);
  r.set_attitude_scale_rad(0.2);
  r.set_k_transition_success(3.0);
  return r;
}

TEST(Reward, TruavHoldTermsMatchHandComputation) {
  const auto t = RewardTerms(TruavReward(), testing::PaperConfig().sim().episode().target(),
                             Success(), HandState());
  // ||(0.5, -1)||^2 = 1.25 over 0.5^2; (12 - 10)^2 over 2^2; 0.01 + 0.04 + 0.09 over 0.2^2.
  EXPECT_DOUBLE_EQ(t[kRewardPositionHold], 0.05 * std::exp(-5.0));
  EXPECT_DOUBLE_EQ(t[kRewardSpeedHold], 0.03 * std::exp(-1.0));
  EXPECT_DOUBLE_EQ(t[kRewardAttitudeHold], 0.04 * std::exp(-3.5));
  // Everything else is REWARD_PROPOSED's, tilt coefficient and jitter cost included.
  EXPECT_DOUBLE_EQ(t[kRewardAttitude], 1.25 * -0.067 * (0.01 + 0.04 + 0.09));
  EXPECT_DOUBLE_EQ(t[kRewardActionChange], -0.00002 * (0.0625 + 0.0 + 0.0625 + 0.0625));
  EXPECT_DOUBLE_EQ(t[kRewardForward], 0.0009 * 10.0);
}

// A state that meets sim.success (5 deg, 1 m, 1 m, 8 m/s) and one that misses each bound in turn.
TEST(Reward, TruavTransitionSuccessIsPaidOnceAtTheEndOfTheTransitionWhenTheCriterionHolds) {
  const config::Target& target = testing::PaperConfig().sim().episode().target();
  RewardInput<double> in = HandState();
  in.y = 0.9;
  in.z = 5.9;
  in.vx_W = 8.1;
  in.euler = {0.08, -0.08, 0.08};  // 4.6 deg
  in.transition_end = 1;
  EXPECT_EQ(RewardTerms(TruavReward(), target, Success(), in)[kRewardTransitionSuccess], 3.0);
  in.transition_end = 0;  // any other step
  EXPECT_EQ(RewardTerms(TruavReward(), target, Success(), in)[kRewardTransitionSuccess], 0.0);
  in.transition_end = 1;
  auto miss = [&](auto change) {
    RewardInput<double> m = in;
    change(m);
    return RewardTerms(TruavReward(), target, Success(), m)[kRewardTransitionSuccess];
  };
  EXPECT_EQ(miss([](auto& m) { m.euler.x = 0.09; }), 0.0);
  EXPECT_EQ(miss([](auto& m) { m.euler.y = -0.09; }), 0.0);
  EXPECT_EQ(miss([](auto& m) { m.euler.z = 0.09; }), 0.0);
  EXPECT_EQ(miss([](auto& m) { m.y = -1.1; }), 0.0);
  EXPECT_EQ(miss([](auto& m) { m.z = 3.9; }), 0.0);
  EXPECT_EQ(miss([](auto& m) { m.vx_W = 7.9; }), 0.0);
  // The paper's variants never pay it.
  config::Reward proposed = TruavReward();
  proposed.set_variant(config::REWARD_PROPOSED);
  EXPECT_EQ(RewardTerms(proposed, target, Success(), in)[kRewardTransitionSuccess], 0.0);
}

TEST(Reward, TruavSpeedHoldPenalisesSpeedAboveTheTargetAsMuchAsBelow) {
  const config::Target& target = testing::PaperConfig().sim().episode().target();
  RewardInput<double> in = HandState();
  in.vx_W = 10.0;
  const double at = RewardTerms(TruavReward(), target, Success(), in)[kRewardSpeedHold];
  EXPECT_DOUBLE_EQ(at, 0.03);
  in.vx_W = 13.0;
  const double above = RewardTerms(TruavReward(), target, Success(), in)[kRewardSpeedHold];
  in.vx_W = 7.0;
  const double below = RewardTerms(TruavReward(), target, Success(), in)[kRewardSpeedHold];
  EXPECT_DOUBLE_EQ(above, below);
  EXPECT_DOUBLE_EQ(above, 0.03 * std::exp(-9.0 / 4.0));
}

TEST(Reward, TruavSurvivingStepIsAlwaysWorthMoreThanTheHoldTermsAlone) {
  // The hold terms are bounded in [0, k]: whatever the state, they never make a step negative.
  RewardInput<double> in = HandState();
  const config::Target& target = testing::PaperConfig().sim().episode().target();
  for (double far : {0.0, 1.0, 10.0, 1e3}) {
    in.y = far;
    in.vx_W = 10 + far;
    in.euler = {far, far, far};
    const auto t = RewardTerms(TruavReward(), target, Success(), in);
    for (int k :
         {kRewardPositionHold, kRewardSpeedHold, kRewardAttitudeHold, kRewardTransitionSuccess}) {
      EXPECT_GE(t[k], 0.0) << RewardTermName(k) << " at " << far;
    }
  }
}

TEST(Reward, StandardVariantDropsTiltCoefficientAndJitterCost) {
  config::Reward r = testing::PaperConfig().sim().reward();
  r.set_variant(config::REWARD_STANDARD);
  const auto t = RewardTerms(r, testing::PaperConfig().sim().episode().target(),
                             testing::PaperConfig().sim().success(), HandState());
  EXPECT_DOUBLE_EQ(t[kRewardAttitude], -0.067 * (0.01 + 0.04 + 0.09));
  EXPECT_DOUBLE_EQ(t[kRewardActionChange], 0.0);
  EXPECT_DOUBLE_EQ(t[kRewardAction], -0.0002 * 1.875);
}

TEST(Reward, ForwardTermRewardsSpeedBelowTheCap) {
  const config::SimConfig& sim = testing::PaperConfig().sim();
  RewardInput<double> in = HandState();
  in.vx_W = 4.0;
  EXPECT_DOUBLE_EQ(
      RewardTerms(sim.reward(), sim.episode().target(), sim.success(), in)[kRewardForward],
      0.0009 * 4.0);
  in.vx_W = -3.0;  // flying backwards is penalised
  EXPECT_DOUBLE_EQ(
      RewardTerms(sim.reward(), sim.episode().target(), sim.success(), in)[kRewardForward],
      0.0009 * -3.0);
}

}  // namespace
}  // namespace truav::sim
