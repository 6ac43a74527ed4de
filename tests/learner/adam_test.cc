// Adam against its closed form, and global gradient-norm clipping at its boundary.
#include "learner/adam.h"

#include <gtest/gtest.h>

#include <cmath>

namespace truav::learner {
namespace {

TEST(Adam, FirstStepMovesEachParameterByLearningRate) {
  // t = 1: m_hat = g, v_hat = g^2, step = lr g / (|g| + eps) = lr sign(g) (eps -> 0).
  Adam adam(3, 0.9, 0.999, 1e-12);
  float p[3] = {1.0f, -2.0f, 0.5f};
  const float g[3] = {0.3f, -4.0f, 1e-3f};
  adam.Step(p, g, 0.01);
  EXPECT_NEAR(p[0], 0.99, 1e-6);
  EXPECT_NEAR(p[1], -1.99, 1e-6);
  EXPECT_NEAR(p[2], 0.49, 1e-6);
  EXPECT_EQ(adam.steps(), 1);
}

TEST(Adam, TwoStepsMatchClosedForm) {
  const double b1 = 0.8, b2 = 0.9, eps = 1e-3, lr = 0.1;
  Adam adam(1, b1, b2, eps);
  float p = 2.0f;
  const float g1 = 0.5f, g2 = -1.5f;
  adam.Step(&p, &g1, lr);
  adam.Step(&p, &g2, lr);
  // By hand.
  double x = 2.0, m = 0, v = 0;
  const double gs[2] = {0.5, -1.5};
  for (int t = 1; t <= 2; ++t) {
    m = b1 * m + (1 - b1) * gs[t - 1];
    v = b2 * v + (1 - b2) * gs[t - 1] * gs[t - 1];
    const double mh = m / (1 - std::pow(b1, t)), vh = v / (1 - std::pow(b2, t));
    x -= lr * mh / (std::sqrt(vh) + eps);
  }
  EXPECT_NEAR(p, x, 1e-6);
  EXPECT_NEAR(adam.m()[0], m, 1e-7);
  EXPECT_NEAR(adam.v()[0], v, 1e-7);
}

TEST(ClipGradNorm, BelowAndAtTheBoundaryUnchanged) {
  float g[2] = {0.3f, 0.4f};  // norm 0.5
  EXPECT_NEAR(ClipGradNorm(g, 2, 0.5), 0.5, 1e-7);
  EXPECT_EQ(g[0], 0.3f);
  EXPECT_EQ(g[1], 0.4f);
  EXPECT_NEAR(ClipGradNorm(g, 2, 1.0), 0.5, 1e-7);
  EXPECT_EQ(g[0], 0.3f);
}

TEST(ClipGradNorm, AboveTheBoundaryScaledToIt) {
  float g[3] = {3.0f, 0.0f, -4.0f};  // norm 5
  EXPECT_NEAR(ClipGradNorm(g, 3, 0.5), 5.0, 1e-6);
  EXPECT_NEAR(g[0], 0.3f, 1e-7);
  EXPECT_NEAR(g[2], -0.4f, 1e-7);
  EXPECT_NEAR(std::sqrt(g[0] * g[0] + g[2] * g[2]), 0.5, 1e-7);
}

}  // namespace
}  // namespace truav::learner
