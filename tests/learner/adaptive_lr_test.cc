// The KL-adaptive learning rate (learn.desired_kl): x1.5 below desired / 2, /1.5 above
// 2 desired, per gradient step, clamped to [learning_rate_min, learning_rate_max], kept in the
// checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/config/load.h"
#include "learner/checkpoint.h"
#include "learner/learner.h"
#include "small_learn.h"
#include "truav/checkpoint.pb.h"

namespace truav::learner {
namespace {

config::LearnConfig AdaptiveLearn(double desired_kl) {
  config::LearnConfig l = SmallPaperLearn();
  l.set_epochs(2);
  l.set_num_minibatches(4);
  l.set_desired_kl(desired_kl);
  l.set_learning_rate_min(1e-4);
  l.set_learning_rate_max(1e-2);
  return l;
}

// Behaviour log-probs far from the policy's (random numbers): the approximate KL of every
// minibatch is of order 1-10 nats, far above a desired 1e-6 and far below a desired 1e3.
SegmentBatch Batch(uint64_t seed) {
  SegmentBatch b;
  b.Resize(4, 32);
  random::Rng rng(seed);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  rng.FillNormal(b.log_prob.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  return b;
}

// The mean of the 8 steps' rates when each multiplies the last by `factor` from 1e-3, clamped.
double MeanOfSteps(double factor) {
  double lr = 1e-3, sum = 0;
  for (int k = 0; k < 8; ++k) {
    lr = std::clamp(lr * factor, 1e-4, 1e-2);
    sum += lr;
  }
  return sum / 8;
}

TEST(AdaptiveLearningRate, RisesToItsUpperBoundWhileTheKlIsSmall) {
  Learner l(AdaptiveLearn(1e3));
  EXPECT_EQ(l.CurrentLearningRate(), 1e-3);
  StatusOr<UpdateStats> u = l.Update(Batch(1));
  ASSERT_TRUE(u.ok()) << u.message();
  ASSERT_EQ(u.value().gradient_steps, 8);
  // 1e-3 * 1.5^k: 1.5e-3, 2.25e-3, 3.375e-3, 5.0625e-3, 7.59375e-3, then the bound 1e-2 (x3).
  EXPECT_DOUBLE_EQ(u.value().learning_rate,
                   (1.5e-3 + 2.25e-3 + 3.375e-3 + 5.0625e-3 + 7.59375e-3 + 3e-2) / 8);
  EXPECT_DOUBLE_EQ(u.value().learning_rate, MeanOfSteps(1.5));
  EXPECT_DOUBLE_EQ(l.CurrentLearningRate(), 1e-2);
  ASSERT_TRUE(l.Update(Batch(2)).ok());
  EXPECT_DOUBLE_EQ(l.CurrentLearningRate(), 1e-2);  // held at the bound
}

TEST(AdaptiveLearningRate, FallsToItsLowerBoundWhileTheKlIsLarge) {
  Learner l(AdaptiveLearn(1e-6));
  StatusOr<UpdateStats> u = l.Update(Batch(1));
  ASSERT_TRUE(u.ok()) << u.message();
  ASSERT_GT(u.value().loss.approx_kl, 2e-6);
  // 1e-3 / 1.5^k: 6.67e-4, 4.44e-4, 2.96e-4, 1.98e-4, 1.32e-4, then the bound 1e-4 (x3).
  EXPECT_DOUBLE_EQ(u.value().learning_rate, MeanOfSteps(1 / 1.5));
  EXPECT_DOUBLE_EQ(l.CurrentLearningRate(), 1e-4);
}

TEST(AdaptiveLearningRate, OffTheScheduleApplies) {
  config::LearnConfig c = AdaptiveLearn(0);
  c.set_anneal_learning_rate(true);
  c.set_total_iterations(4);
  Learner l(c);
  StatusOr<UpdateStats> u = l.Update(Batch(1));
  ASSERT_TRUE(u.ok());
  EXPECT_DOUBLE_EQ(u.value().learning_rate, 1e-3);
  EXPECT_DOUBLE_EQ(l.CurrentLearningRate(), 1e-3 * 0.75);
}

TEST(AdaptiveLearningRate, TheCheckpointKeepsItAndRefusesOneOutOfBounds) {
  Learner l(AdaptiveLearn(1e-6));
  ASSERT_TRUE(l.Update(Batch(1)).ok());
  const double lr = l.CurrentLearningRate();
  StatusOr<Learner> back = DecodeLearner(EncodeLearner(l), "mem");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back.value().CurrentLearningRate(), lr);

  learn::LearnerState p = l.ToProto();
  p.set_adaptive_learning_rate(0.5);  // above learning_rate_max
  StatusOr<Learner> bad = Learner::FromProto(p);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("adaptive_learning_rate"), std::string::npos) << bad.message();
  // A checkpoint without the field (an older format) starts the rate at learning_rate.
  p.set_adaptive_learning_rate(0);
  StatusOr<Learner> old = Learner::FromProto(p);
  ASSERT_TRUE(old.ok()) << old.message();
  EXPECT_EQ(old.value().CurrentLearningRate(), 1e-3);
}

}  // namespace
}  // namespace truav::learner
