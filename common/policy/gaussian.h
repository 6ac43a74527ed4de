// The diagonal Gaussian policy with a state-independent log standard deviation:
//   a ~ N(mu(s), diag(sigma^2)), sigma_j = exp(log_std_j)
//   log pi(a|s) = sum_j [ -0.5 ((a_j - mu_j) / sigma_j)^2 - log_std_j ] - 0.5 k log(2 pi)
//   entropy     = sum_j log_std_j + 0.5 k (1 + log(2 pi))
// Clipped actions: the environment clips each sampled component to [-1, 1], but the learner
// stores and scores the UNCLIPPED sample, so the ratio of Eq. 9 compares densities of what was
// actually drawn and the gradient is that of an ordinary Gaussian (no squashing Jacobian). The
// clipping is then part of the environment.
#pragma once

#include <cmath>
#include <numbers>

namespace truav::policy {

// 0.5 log(2 pi), the per-dimension constant of the log-density.
inline constexpr double kHalfLog2Pi = 0.91893853320467274178;

// Entropy of the policy (nats) for log-std values log_std[0, k).
template <class S>
double GaussianEntropy(const S* log_std, int k) {
  double h = 0;
  for (int j = 0; j < k; ++j) h += static_cast<double>(log_std[j]) + 0.5 + kHalfLog2Pi;
  return h;
}

}  // namespace truav::policy
