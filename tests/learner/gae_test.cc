// GAE against hand-computed values, with a crash and a time limit inside one segment.
#include "learner/gae.h"

#include <gtest/gtest.h>

namespace truav::learner {
namespace {

TEST(Gae, NoEpisodeEndBootstrapsFromLastValue) {
  // gamma 0.5, lambda 0.5. deltas: d2 = 1 + 0.5*4 - 3 = 0, d1 = 1 + 0.5*3 - 2 = 0.5,
  // d0 = 1 + 0.5*2 - 1 = 1. A2 = 0, A1 = 0.5, A0 = 1 + 0.25*0.5 = 1.125.
  const double r[3] = {1, 1, 1}, v[3] = {1, 2, 3}, tv[3] = {0, 0, 0};
  const uint8_t no[3] = {0, 0, 0};
  double a[3], ret[3];
  Gae(3, 0.5, 0.5, r, v, no, no, tv, 4.0, a, ret);
  EXPECT_DOUBLE_EQ(a[2], 0.0);
  EXPECT_DOUBLE_EQ(a[1], 0.5);
  EXPECT_DOUBLE_EQ(a[0], 1.125);
  EXPECT_DOUBLE_EQ(ret[0], 2.125);
  EXPECT_DOUBLE_EQ(ret[2], 3.0);
}

TEST(Gae, TerminationAndTruncationInOneSegment) {
  // Steps 0-1: episode A, crashes at step 1. Steps 2-3: episode B, reaches the step limit at
  // step 3 (final observation value 10). Step 4: episode C, cut by the segment end (last value 6).
  const double gamma = 0.9, lambda = 0.8;
  const double r[5] = {1, 2, 3, 4, 5};
  const double v[5] = {0.5, 1.5, 2.5, 3.5, 4.5};
  const uint8_t term[5] = {0, 1, 0, 0, 0};
  const uint8_t trunc[5] = {0, 0, 0, 1, 0};
  const double tv[5] = {-100, -100, -100, 10, -100};  // only tv[3] may be read
  double a[5], ret[5];
  Gae(5, gamma, lambda, r, v, term, trunc, tv, 6.0, a, ret);
  const double d4 = 5 + 0.9 * 6 - 4.5;    // 5.9
  const double d3 = 4 + 0.9 * 10 - 3.5;   // 9.5, bootstrap from the final observation
  const double d2 = 3 + 0.9 * 3.5 - 2.5;  // 3.65
  const double d1 = 2 + 0.0 - 1.5;        // 0.5, a crash has no future
  const double d0 = 1 + 0.9 * 1.5 - 0.5;  // 1.85
  EXPECT_NEAR(a[4], d4, 1e-12);
  EXPECT_NEAR(a[3], d3, 1e-12);  // no carry from episode C
  EXPECT_NEAR(a[2], d2 + gamma * lambda * d3, 1e-12);
  EXPECT_NEAR(a[1], d1, 1e-12);  // no carry from episode B
  EXPECT_NEAR(a[0], d0 + gamma * lambda * d1, 1e-12);
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(ret[t], a[t] + v[t], 1e-12);
}

TEST(Gae, TerminationWinsOverTruncation) {
  const double r[1] = {1}, v[1] = {2}, tv[1] = {50};
  const uint8_t yes[1] = {1};
  double a[1], ret[1];
  Gae(1, 0.9, 0.95, r, v, yes, yes, tv, 7.0, a, ret);
  EXPECT_DOUBLE_EQ(a[0], -1.0);
}

TEST(Gae, LambdaOneIsMonteCarloMinusValue) {
  // lambda 1: A_t = sum gamma^k r_{t+k} + gamma^(T-t) V(s_T) - V(s_t) (Eq. 8 with a bootstrap).
  const double r[3] = {1, 2, 3}, v[3] = {0.3, -0.2, 0.7}, tv[3] = {0, 0, 0};
  const uint8_t no[3] = {0, 0, 0};
  double a[3], ret[3];
  Gae(3, 0.9, 1.0, r, v, no, no, tv, 2.0, a, ret);
  EXPECT_NEAR(a[0], 1 + 0.9 * 2 + 0.81 * 3 + 0.729 * 2.0 - 0.3, 1e-12);
}

}  // namespace
}  // namespace truav::learner
