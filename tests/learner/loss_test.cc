// The PPO clip of Eq. 9 at and around its boundary, and the loss values on a hand-made case.
#include "learner/loss.h"

#include <gtest/gtest.h>

#include <cmath>

namespace truav::learner {
namespace {

// One sample; log-std 0 so log pi = -0.5 |a - mu|^2 - 2 log(2 pi). Networks 12-2-4 / 12-2-1 with
// zero weights: mu = 0 and V = the output bias.
struct OneSample {
  ActorCriticLayout layout{policy::MlpShape({policy::kObsDim, 2, policy::kActDim}),
                           policy::MlpShape({policy::kObsDim, 2, 1})};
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

// Each side of the boundary 1 + eps, a relative 1e-9 away (far above the ulps by which
// exp(log r) misses r): just inside, the unclipped branch and its gradient; just outside, the
// clipped value and no gradient. Likewise each side of 1 - eps for a negative advantage.
TEST(PpoClip, EachSideOfTheBoundaryTakesItsOwnBranch) {
  const double hi = 1.1, lo = 0.9;
  OneSample inside(hi * (1 - 1e-9), 2.0);
  LossStats st = inside.Run(0.1);
  EXPECT_NEAR(st.policy_loss, -hi * (1 - 1e-9) * 2.0, 1e-12);
  EXPECT_NEAR(inside.dlog_std0(), -hi * 2.0 * (0.25 - 1), 1e-8);
  EXPECT_EQ(st.clip_fraction, 0.0);
  OneSample outside(hi * (1 + 1e-9), 2.0);
  st = outside.Run(0.1);
  EXPECT_NEAR(st.policy_loss, -hi * 2.0, 1e-12);
  EXPECT_EQ(outside.dlog_std0(), 0.0);
  EXPECT_EQ(st.clip_fraction, 1.0);
  OneSample inside_lo(lo * (1 + 1e-9), -2.0);
  st = inside_lo.Run(0.1);
  EXPECT_NEAR(inside_lo.dlog_std0(), lo * 2.0 * (0.25 - 1), 1e-8);
  EXPECT_EQ(st.clip_fraction, 0.0);
  OneSample outside_lo(lo * (1 - 1e-9), -2.0);
  st = outside_lo.Run(0.1);
  EXPECT_NEAR(st.policy_loss, lo * 2.0, 1e-12);
  EXPECT_EQ(outside_lo.dlog_std0(), 0.0);
  EXPECT_EQ(st.clip_fraction, 1.0);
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

// A 2-2-1 network with hand-set weights: the output is worked out by hand, ReLU included (one
// sample with both hidden units on, one with one of them at 0).
TEST(Mlp, HandSetWeightsGiveTheHandComputedOutput) {
  const policy::MlpShape shape({2, 2, 1});
  ASSERT_EQ(shape.num_params(), 9);
  // W0 = [[1, -1], [2, 0.5]] column-major, b0 = (0.5, -3), W1 = [0.25, -1], b1 = 0.1.
  const std::vector<double> p = {1, 2, -1, 0.5, 0.5, -3, 0.25, -1, 0.1};
  policy::Mat<double> x(2, 2);
  x << 3, 2, 1, -2;  // samples (3, 1) and (2, -2) as columns
  policy::MlpWorkspace<double> ws;
  ws.Resize(shape, 2);
  policy::MlpForward(shape, p.data(), x, &ws);
  // (3, 1): hidden (3 - 1 + 0.5, 6 + 0.5 - 3) = (2.5, 3.5); out 0.625 - 3.5 + 0.1 = -2.775.
  // (2, -2): hidden (2 + 2 + 0.5, relu(4 - 1 - 3)) = (4.5, 0); out 1.125 + 0.1 = 1.225.
  EXPECT_NEAR(ws.output()(0, 0), -2.775, 1e-12);
  EXPECT_NEAR(ws.output()(0, 1), 1.225, 1e-12);
  EXPECT_NEAR(ws.act[0](1, 1), 0.0, 1e-12);  // the hidden unit at relu(0)
  EXPECT_NEAR(ws.act[0](1, 0), 3.5, 1e-12);
}

// The value loss (plain and clipped), the entropy and the total of loss.h's formula, against
// values worked out by hand: log-std 0 gives H = 4 (0.5 + 0.5 log 2 pi) = 5.6757541; V is the
// value network's output bias.
TEST(LossValues, ValueClippingEntropyAndTotalMatchHandValues) {
  OneSample t(1.0, 0.3);  // ratio 1: L_pi = -A = -0.3
  const int v_bias = t.layout.value_offset + t.layout.value.bias_offset(1);
  LossOptions o;
  o.clip_range = 0.2;
  o.value_coef = 0.5;
  o.entropy_coef = 0.01;
  // V = 2, R = 0.5, no value clipping: L_V = 0.5 (2 - 0.5)^2 = 1.125.
  t.params[v_bias] = 2.0;
  t.b.returns[0] = 0.5;
  LossStats s = LossAndGradient(t.layout, o, t.params.data(), t.b, &t.ws, t.grad.data());
  EXPECT_NEAR(s.policy_loss, -0.3, 1e-12);
  EXPECT_NEAR(s.value_loss, 1.125, 1e-12);
  EXPECT_NEAR(s.entropy, 5.6757541328186907, 1e-12);
  EXPECT_NEAR(s.loss, -0.3 + 0.5 * 1.125 - 0.01 * 5.6757541328186907, 1e-12);
  EXPECT_NEAR(t.grad[v_bias], 0.5 * (2.0 - 0.5), 1e-12);  // value_coef (V - R)
  // Value clipping at c = 0.2 around V_old = 0: V = 0.6 is clipped to 0.2, whose error
  // (0.2 - 0.5)^2 = 0.09 beats the unclipped 0.01: L_V = 0.045, and no gradient reaches V.
  o.value_clip_range = 0.2;
  t.params[v_bias] = 0.6;
  t.b.old_values[0] = 0.0;
  s = LossAndGradient(t.layout, o, t.params.data(), t.b, &t.ws, t.grad.data());
  EXPECT_NEAR(s.value_loss, 0.045, 1e-12);
  EXPECT_NEAR(t.grad[v_bias], 0.0, 1e-12);
  // Inside the clip range the clipped and unclipped values are the same.
  t.params[v_bias] = 0.9;
  t.b.old_values[0] = 0.8;  // within 0.2: clipped V = V, L_V = 0.5 (0.4)^2 = 0.08
  s = LossAndGradient(t.layout, o, t.params.data(), t.b, &t.ws, t.grad.data());
  EXPECT_NEAR(s.value_loss, 0.08, 1e-12);
}

}  // namespace
}  // namespace truav::learner
