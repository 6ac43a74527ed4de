#include "common/random/episode_rng.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace truav::random {
namespace {

constexpr double kPi = std::numbers::pi;

// Phi^-1(u) by Newton's method on erfc, from a rational first guess; only used to build the table.
double InverseNormalCdf(double u) {
  double x = std::sqrt(-2.0 * std::log(std::min(u, 1 - u)));
  x = x - (2.515517 + 0.802853 * x + 0.010328 * x * x) /
              (1 + 1.432788 * x + 0.189269 * x * x + 0.001308 * x * x * x);
  if (u < 0.5) x = -x;
  for (int k = 0; k < 60; ++k) {
    const double f = 0.5 * std::erfc(-x / std::sqrt(2.0)) - u;
    const double df = std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi);
    const double step = f / df;
    x -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return x;
}

constexpr int kTableBits = 12;
constexpr int kTableSize = 1 << kTableBits;

struct NormalTable {
  double q[kTableSize + 1];
  NormalTable() {
    const double edge = 0.5 / kTableSize;
    for (int k = 0; k <= kTableSize; ++k) {
      const double u = std::clamp(static_cast<double>(k) / kTableSize, edge, 1 - edge);
      q[k] = InverseNormalCdf(u);
    }
    // The distribution is uniform between neighbouring quantiles: its variance is the mean over
    // the segments of (a^2 + a b + b^2) / 3 (its mean is 0 by symmetry).
    double var = 0;
    for (int k = 0; k < kTableSize; ++k) {
      var += (q[k] * q[k] + q[k] * q[k + 1] + q[k + 1] * q[k + 1]) / 3.0;
    }
    var /= kTableSize;
    const double s = 1.0 / std::sqrt(var);
    for (double& v : q) v *= s;
  }
};

const NormalTable& Table() {
  static const NormalTable t;
  return t;
}

}  // namespace

double StdNormal(uint64_t bits) {
  const NormalTable& t = Table();
  const int k = static_cast<int>(bits >> (64 - kTableBits));
  const double f = static_cast<double>((bits >> 11) & ((1ull << (53 - kTableBits)) - 1)) *
                   (1.0 / static_cast<double>(1ull << (53 - kTableBits)));
  return t.q[k] + f * (t.q[k + 1] - t.q[k]);
}

}  // namespace truav::random
