// The PPO clip of Eq. 9 at and around its boundary, and the loss values on a hand-made case.
#include <gtest/gtest.h>

#include <cmath>

#include "learner/loss.h"

namespace truav::learner {
namespace {

// One sample; log-std 0 so log pi = -0.5 |a - mu|^2 - 2 log(2 pi). Networks 12-2-4 / 12-2-1 with
// zero weights: mu = 0 and V = the output bias.
struct OneSample {
  ActorCriticLayout layout{MlpShape({kObsDim, 2, kActDim}), MlpShape({kObsDim, 2, 1})};
  std::vector<double> params = std::vector<double>(layout.num_params, 0.0);
  LossBatch<double> b;
  LossWorkspace<double> ws;
  std::vector<double> grad = std::vector<double>(layout.num_params, 0.0);
  OneSample(double ratio, double advantage) {
    b.Resize(1);
    b.obs.setOnes();
    b.actions.setConstant(0.5);
    const double log_pi = -0.5 * 4 * 0.25 - 4 * 0.91893853320467274178;
    b.old_log_prob[0] = log_pi - std::log(ratio);
    b.advantages[0] = advantage;
    b.returns[0] = 0;
    b.old_values[0] = 0;
  }
  LossStats Run(double clip) {
    LossOptions o;
    o.clip_range = clip;
    o.value_coef = 0;
    return LossAndGradient(layout, o, params.data(), b, &ws, grad.data());
  }
  // d L / d log_std_0 = -r A (z^2 - 1) = -r A (0.25 - 1) when the ratio is not clipped.
  double dlog_std0() const { return grad[layout.log_std_offset]; }
};

TEST(PpoClip, InsideTheIntervalTheGradientFlows) {
  OneSample s(1.05, 2.0);
  const LossStats st = s.Run(0.1);
  EXPECT_NEAR(st.policy_loss, -1.05 * 2.0, 1e-12);
  EXPECT_NEAR(s.dlog_std0(), -1.05 * 2.0 * (0.25 - 1), 1e-12);
  EXPECT_EQ(st.clip_fraction, 0.0);
}

TEST(PpoClip, AtTheBoundaryTheUnclippedBranchIsTaken) {
  OneSample s(1.1, 2.0);
  const LossStats st = s.Run(0.1);
  EXPECT_NEAR(st.policy_loss, -1.1 * 2.0, 1e-12);
  EXPECT_NEAR(s.dlog_std0(), -1.1 * 2.0 * (0.25 - 1), 1e-9);
}

TEST(PpoClip, BeyondTheBoundaryOnTheFavouredSideTheGradientIsZero) {
  OneSample up(1.2, 2.0);  // A > 0, r > 1 + eps: clipped
  LossStats st = up.Run(0.1);
  EXPECT_NEAR(st.policy_loss, -1.1 * 2.0, 1e-12);
  EXPECT_EQ(up.dlog_std0(), 0.0);
  EXPECT_EQ(st.clip_fraction, 1.0);
  OneSample down(0.8, -2.0);  // A < 0, r < 1 - eps: clipped
  st = down.Run(0.1);
  EXPECT_NEAR(st.policy_loss, 0.9 * 2.0, 1e-12);
  EXPECT_EQ(down.dlog_std0(), 0.0);
}

TEST(PpoClip, BeyondTheBoundaryOnTheOtherSideTheGradientFlows) {
  OneSample s(0.8, 2.0);  // A > 0, r < 1 - eps: min picks r A, not clipped
  const LossStats st = s.Run(0.1);
  EXPECT_NEAR(st.policy_loss, -0.8 * 2.0, 1e-12);
  EXPECT_NEAR(s.dlog_std0(), -0.8 * 2.0 * (0.25 - 1), 1e-9);
  EXPECT_EQ(st.clip_fraction, 1.0);  // |r - 1| > eps still counts as clipped in diagnostics
}

TEST(PpoClip, ApproxKlIsZeroAtRatioOne) {
  OneSample s(1.0, 1.0);
  EXPECT_NEAR(s.Run(0.1).approx_kl, 0.0, 1e-15);
  OneSample t(1.5, 1.0);
  EXPECT_NEAR(t.Run(0.1).approx_kl, (1.5 - 1) - std::log(1.5), 1e-12);
}

}  // namespace
}  // namespace truav::learner
