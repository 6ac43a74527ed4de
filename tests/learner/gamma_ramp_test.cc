// The discount ramp (learn.gamma_ramp_iterations, gamma_initial): the horizon 1 / (1 - gamma)
// grows linearly from gamma_initial's to gamma's over the ramp, and the advantages use it.
#include <gtest/gtest.h>

#include "learner/learner.h"
#include "small_learn.h"

namespace truav::learner {
namespace {

config::LearnConfig SmallLearn(double gamma) {
  config::LearnConfig l = SmallPaperLearn();
  l.set_epochs(1);
  l.set_num_minibatches(2);
  l.set_gamma(gamma);
  return l;
}

// Rewards of one sign and no terminations: the returns, and so the value step, depend on gamma.
SegmentBatch Batch() {
  SegmentBatch b;
  b.Resize(4, 16);
  random::Rng rng(3);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  for (double& r : b.reward) r = 1.0;
  rng.FillNormal(b.log_prob.data(), b.rows());
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  return b;
}

TEST(GammaRamp, TheHorizonGrowsLinearlyToGammasAndStaysThere) {
  config::LearnConfig c = SmallLearn(0.98);  // horizon 50 steps
  c.set_gamma_ramp_iterations(4);
  c.set_gamma_initial(0.9);  // horizon 10
  Learner l(c);
  const SegmentBatch b = Batch();
  // Horizons 10, 20, 30, 40, then 50 from iteration 4 on.
  const double expected[] = {0.9, 0.95, 1 - 1 / 30.0, 0.975, 0.98, 0.98};
  for (double g : expected) {
    EXPECT_NEAR(l.CurrentGamma(), g, 1e-15) << "iteration " << l.iteration();
    ASSERT_TRUE(l.Update(b).ok());
  }
  EXPECT_EQ(Learner(SmallLearn(0.98)).CurrentGamma(), 0.98);  // no ramp
}

// At iteration 0 a ramped learner updates exactly as one whose gamma is the ramp's start, and
// not as one with its own gamma.
TEST(GammaRamp, TheAdvantagesUseTheRampsDiscount) {
  config::LearnConfig ramped = SmallLearn(0.98);
  ramped.set_gamma_ramp_iterations(10);
  ramped.set_gamma_initial(0.9);
  Learner a(ramped), start(SmallLearn(0.9)), end(SmallLearn(0.98));
  const SegmentBatch b = Batch();
  ASSERT_TRUE(a.Update(b).ok());
  ASSERT_TRUE(start.Update(b).ok());
  ASSERT_TRUE(end.Update(b).ok());
  EXPECT_EQ(a.params(), start.params());
  EXPECT_NE(a.params(), end.params());
}

}  // namespace
}  // namespace truav::learner
