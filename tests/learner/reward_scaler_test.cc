// Reward scaling against hand sequences: rewards divided by the running standard deviation of
// the discounted return ret <- gamma ret + r, reset after an episode ends, per segment stream,
// the statistics merged over batches (Chan et al.) and including the current batch.
#include "learner/reward_scaler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace truav::learner {
namespace {

SegmentBatch Batch(int segments, int steps, const std::vector<double>& rewards,
                   const std::vector<uint8_t>& terminated) {
  SegmentBatch b;
  b.Resize(segments, steps);
  b.reward = rewards;
  b.terminated = terminated;
  return b;
}

// gamma 0.5, one stream. Batch 1, rewards (1, 2, 3): returns 1, 2.5, 4.25, mean 31/12, variance
// 127/72 = 1.7639 (the prior variance 1 has weight 0), so the rewards are divided by 1.3281.
// Batch 2, rewards (0, -1) with a crash at the first step: returns 0.5 * 4.25 = 2.125, then
// (reset) -1: mean 0.5625, variance 2.4414; merged with batch 1 (3 and 2 samples): mean 1.775,
// variance (3 * 1.7639 + 2 * 2.4414 + 2.0208^2 * 3 * 2 / 5) / 5 = 3.015.
TEST(RewardScaler, DividesByTheRunningStdOfTheDiscountedReturnOfAHandSequence) {
  RewardScaler scaler(true, 0.5);
  std::vector<double> out;
  scaler.Apply(Batch(1, 3, {1, 2, 3}, {0, 0, 0}), &out);
  const double sd1 = std::sqrt(127.0 / 72.0 + 1e-8);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[0], 1 / sd1, 1e-12);
  EXPECT_NEAR(out[1], 2 / sd1, 1e-12);
  EXPECT_NEAR(out[2], 3 / sd1, 1e-12);
  EXPECT_NEAR(scaler.stddev(), 1.3281147913071703, 1e-12);
  scaler.Apply(Batch(1, 2, {0, -1}, {1, 0}), &out);
  const double sd2 = std::sqrt(3.015 + 1e-8);
  EXPECT_EQ(out[0], 0.0);
  EXPECT_NEAR(out[1], -1 / sd2, 1e-12);
  const learn::RewardScaler state = scaler.ToProto();
  EXPECT_DOUBLE_EQ(state.count(), 5.0);
  EXPECT_NEAR(state.mean(), 1.775, 1e-12);
  EXPECT_NEAR(state.var(), 3.015, 1e-12);
  ASSERT_EQ(state.running_return_size(), 1);
  EXPECT_EQ(state.running_return(0), -1.0);  // carried into the next batch
}

// Segment s of every batch continues stream s. Batch 1: streams start at 1 and 3 (mean 2,
// variance 1). Batch 2, rewards (1, -1): returns 0.5 + 1 = 1.5 and 1.5 - 1 = 0.5 (mean 1,
// variance 0.25); merged: mean 1.5, variance (2 + 0.5 + 1 * 2 * 2 / 4) / 4 = 0.875. Swapped
// streams would give 2.5 and -0.5 (variance 2.25).
TEST(RewardScaler, EachSegmentContinuesItsOwnStream) {
  RewardScaler scaler(true, 0.5);
  std::vector<double> out;
  scaler.Apply(Batch(2, 1, {1, 3}, {0, 0}), &out);
  EXPECT_NEAR(scaler.stddev(), std::sqrt(1.0 + 1e-8), 1e-12);
  scaler.Apply(Batch(2, 1, {1, -1}, {0, 0}), &out);
  EXPECT_NEAR(out[0], 1 / std::sqrt(0.875 + 1e-8), 1e-12);
  EXPECT_NEAR(out[1], -1 / std::sqrt(0.875 + 1e-8), 1e-12);
}

// A time limit ends the return like a crash does.
TEST(RewardScaler, ATruncatedStepAlsoResetsTheReturn) {
  RewardScaler scaler(true, 0.5);
  std::vector<double> out;
  SegmentBatch b = Batch(1, 2, {2, 2}, {0, 0});
  b.truncated = {1, 0};
  scaler.Apply(b, &out);  // returns 2 and (reset) 2: variance 0
  EXPECT_NEAR(scaler.stddev(), std::sqrt(1e-8), 1e-15);
}

TEST(RewardScaler, DisabledLeavesTheRewards) {
  RewardScaler scaler(false, 0.5);
  std::vector<double> out;
  scaler.Apply(Batch(1, 3, {1, 2, 3}, {0, 0, 0}), &out);
  EXPECT_EQ(out, (std::vector<double>{1, 2, 3}));
}

}  // namespace
}  // namespace truav::learner
