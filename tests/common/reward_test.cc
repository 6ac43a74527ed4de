// Eq. 11, term by term, on a hand-computed state.
#include "common/sim/reward.h"

#include <gtest/gtest.h>

#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

RewardInput<double> HandState() {
  RewardInput<double> in;
  in.y = 0.5;
  in.z = 4.0;              // dz = -1
  in.vx_W = 12.0;          // above v_max = 10: clamped
  in.vy_W = 1.0;
  in.vz_W = -2.0;
  in.euler = {0.1, -0.2, 0.3};
  in.p = 1.0;
  in.q = 2.0;
  in.r = -2.0;
  in.tilt = kPi / 2;
  in.action = {0.5, -0.5, 1.0, 0.0};
  in.prev_action = {0.0, -0.5, 0.5, 0.5};
  return in;
}

TEST(Reward, ProposedTermsMatchHandComputation) {
  const config::SimConfig& sim = testing::PaperConfig().sim();
  const auto t = RewardTerms(sim.reward(), sim.episode().target(), HandState());
  EXPECT_DOUBLE_EQ(t[kRewardSurvival], 0.1);
  EXPECT_DOUBLE_EQ(t[kRewardPosition], -0.002 * (0.25 + 1.0));
  EXPECT_DOUBLE_EQ(t[kRewardForward], 0.0009 * 10.0);
  EXPECT_DOUBLE_EQ(t[kRewardVelocityYZ], -0.0003 * (1.0 + 4.0));
  // f(pi/2) = 1 + 0.5 (pi/2) / pi = 1.25
  EXPECT_DOUBLE_EQ(t[kRewardAttitude], 1.25 * -0.067 * (0.01 + 0.04 + 0.09));
  EXPECT_DOUBLE_EQ(t[kRewardRates], -0.0002 * (1.0 + 4.0 + 4.0));
  EXPECT_DOUBLE_EQ(t[kRewardAction], -0.0002 * (0.25 + 0.25 + 1.0 + 0.0));
  EXPECT_DOUBLE_EQ(t[kRewardActionChange], -0.00002 * (0.25 + 0.0 + 0.25 + 0.25));
}

TEST(Reward, StandardVariantDropsTiltCoefficientAndJitterCost) {
  config::Reward r = testing::PaperConfig().sim().reward();
  r.set_variant(config::REWARD_STANDARD);
  const auto t = RewardTerms(r, testing::PaperConfig().sim().episode().target(), HandState());
  EXPECT_DOUBLE_EQ(t[kRewardAttitude], -0.067 * (0.01 + 0.04 + 0.09));
  EXPECT_DOUBLE_EQ(t[kRewardActionChange], 0.0);
  EXPECT_DOUBLE_EQ(t[kRewardAction], -0.0002 * 1.5);
}

TEST(Reward, ForwardTermRewardsSpeedBelowTheCap) {
  const config::SimConfig& sim = testing::PaperConfig().sim();
  RewardInput<double> in = HandState();
  in.vx_W = 4.0;
  EXPECT_DOUBLE_EQ(RewardTerms(sim.reward(), sim.episode().target(), in)[kRewardForward],
                   0.0009 * 4.0);
  in.vx_W = -3.0;  // flying backwards is penalised
  EXPECT_DOUBLE_EQ(RewardTerms(sim.reward(), sim.episode().target(), in)[kRewardForward],
                   0.0009 * -3.0);
}

}  // namespace
}  // namespace truav::sim
