// The analytic gradients of the PPO and A2C losses against central finite differences, in double
// precision, for every parameter of both networks and the log-std.
#include <gtest/gtest.h>

#include <cmath>

#include "common/random/rng.h"
#include "learner/loss.h"

namespace truav::learner {
namespace {

constexpr int kBatch = 16;

struct Problem {
  ActorCriticLayout layout;
  std::vector<double> params;
  LossBatch<double> batch;
};

// Small networks of different widths (a transposed weight would not fit), random weights and
// biases, a random batch. Behaviour log-probs and old values are offset from the current ones so
// that some samples are clipped and some not; none lie within `margin` of a clip boundary.
Problem MakeProblem(const LossOptions& o, uint64_t seed) {
  Problem p;
  p.layout = ActorCriticLayout(policy::MlpShape({policy::kObsDim, 32, 24, policy::kActDim}),
                               policy::MlpShape({policy::kObsDim, 20, 28, 1}));
  random::Rng rng(seed);
  p.params.resize(p.layout.num_params);
  rng.FillNormal(p.params.data(), p.layout.num_params);
  for (double& v : p.params) v *= 0.3;
  for (int j = 0; j < policy::kActDim; ++j) p.params[p.layout.log_std_offset + j] = -0.5 + 0.2 * j;
  LossBatch<double>& b = p.batch;
  b.Resize(kBatch);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.advantages.data(), kBatch);
  rng.FillNormal(b.returns.data(), kBatch);
  // Current log-probs and values, to place the behaviour ones relative to them.
  LossWorkspace<double> ws;
  std::vector<double> grad(p.layout.num_params);
  b.old_log_prob.setZero();
  b.old_values.setZero();
  LossAndGradient(p.layout, o, p.params.data(), b, &ws, grad.data());
  const double margin = 1e-3;
  for (int i = 0; i < kBatch; ++i) {
    double log_ratio;
    do {
      log_ratio = 0.6 * (rng.Uniform() - 0.5);
    } while (std::abs(std::exp(log_ratio) - (1 + o.clip_range)) < margin ||
             std::abs(std::exp(log_ratio) - (1 - o.clip_range)) < margin);
    b.old_log_prob[i] = ws.log_prob[i] - log_ratio;
    const double v = ws.value.output()(0, i);
    double dv, e, ec;
    do {
      dv = 1.0 * (rng.Uniform() - 0.5);
      const double c = o.value_clip_range;
      const double vclip = v - dv + std::clamp(dv, -c, c);
      e = v - b.returns[i];
      ec = vclip - b.returns[i];
    } while (o.value_clip_range > 0 && (std::abs(std::abs(dv) - o.value_clip_range) < margin ||
                                        std::abs(e * e - ec * ec) < margin));
    b.old_values[i] = v - dv;
  }
  return p;
}

double Loss(const Problem& p, const LossOptions& o, const std::vector<double>& params) {
  LossWorkspace<double> ws;
  std::vector<double> grad(params.size());
  return LossAndGradient(p.layout, o, params.data(), p.batch, &ws, grad.data()).loss;
}

// Relative error |g - fd| / max(|g|, |fd|) for every parameter; parameters whose gradient is
// below 1e-7 in both (where the roundoff of the differences, ~1e-10, dominates) must agree to
// 1e-10 absolutely.
void ExpectGradientMatches(const LossOptions& o, uint64_t seed) {
  Problem p = MakeProblem(o, seed);
  LossWorkspace<double> ws;
  std::vector<double> grad(p.layout.num_params);
  const LossStats st = LossAndGradient(p.layout, o, p.params.data(), p.batch, &ws, grad.data());
  if (o.kind == LossKind::kPpo) {
    ASSERT_GT(st.clip_fraction, 0.1) << "the check must cover clipped samples";
    ASSERT_LT(st.clip_fraction, 0.9) << "the check must cover unclipped samples";
  }
  const double h = 1e-6;
  double worst = 0;
  int checked = 0;
  for (int k = 0; k < p.layout.num_params; ++k) {
    std::vector<double> plus = p.params, minus = p.params;
    plus[k] += h;
    minus[k] -= h;
    const double fd = (Loss(p, o, plus) - Loss(p, o, minus)) / (2 * h);
    const double scale = std::max(std::abs(fd), std::abs(grad[k]));
    if (scale < 1e-7) {
      EXPECT_NEAR(grad[k], fd, 1e-10) << "parameter " << k;
      continue;
    }
    const double rel = std::abs(grad[k] - fd) / scale;
    worst = std::max(worst, rel);
    ++checked;
    EXPECT_LT(rel, 1e-4) << "parameter " << k << " analytic " << grad[k] << " numeric " << fd;
  }
  // Dead ReLUs and clipped samples give exact zeros; most parameters still carry a gradient.
  EXPECT_GT(checked, p.layout.num_params * 3 / 4);
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(LossGradient, PpoClippedSurrogateMatchesFiniteDifferences) {
  LossOptions o;
  o.kind = LossKind::kPpo;
  o.clip_range = 0.1;
  o.value_coef = 0.5;
  ExpectGradientMatches(o, 1);
}

TEST(LossGradient, PpoWithValueClipAndEntropyMatchesFiniteDifferences) {
  LossOptions o;
  o.kind = LossKind::kPpo;
  o.clip_range = 0.15;
  o.value_clip_range = 0.2;
  o.entropy_coef = 0.01;
  o.value_coef = 0.7;
  ExpectGradientMatches(o, 2);
}

TEST(LossGradient, A2cMatchesFiniteDifferences) {
  LossOptions o;
  o.kind = LossKind::kA2c;
  o.value_coef = 0.5;
  o.entropy_coef = 0.003;
  ExpectGradientMatches(o, 3);
}

// At r = 1 the PPO and A2C policy gradients coincide: d(r A)/dtheta = A dlog pi/dtheta.
TEST(LossGradient, PpoEqualsA2cAtRatioOne) {
  LossOptions ppo;
  ppo.kind = LossKind::kPpo;
  Problem p = MakeProblem(ppo, 4);
  LossWorkspace<double> ws;
  std::vector<double> g(p.layout.num_params), g2(p.layout.num_params);
  p.batch.old_log_prob.setZero();
  LossAndGradient(p.layout, ppo, p.params.data(), p.batch, &ws, g.data());
  p.batch.old_log_prob = ws.log_prob;
  LossAndGradient(p.layout, ppo, p.params.data(), p.batch, &ws, g.data());
  LossOptions a2c = ppo;
  a2c.kind = LossKind::kA2c;
  LossAndGradient(p.layout, a2c, p.params.data(), p.batch, &ws, g2.data());
  for (int k = 0; k < p.layout.num_params; ++k) EXPECT_NEAR(g[k], g2[k], 1e-12) << k;
}

}  // namespace
}  // namespace truav::learner
