#include "common/random/rng.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace truav::random {

void Rng::Seed(uint64_t seed) {
  // splitmix64, the seeding recommended by xoshiro's authors; never yields the all-zero state.
  uint64_t z = seed;
  for (uint64_t& w : s_) w = SplitMix64(z);
}

template <class T>
void Rng::FillNormal(T* out, int n) {
  for (int i = 0; i < n; i += 2) {
    // u1 in (0, 1] so the log is finite.
    const double u1 = 1.0 - Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    out[i] = static_cast<T>(r * std::cos(a));
    if (i + 1 < n) out[i + 1] = static_cast<T>(r * std::sin(a));
  }
}

void Rng::Shuffle(std::vector<int>& v) {
  for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) {
    std::swap(v[i], v[Below(static_cast<uint32_t>(i + 1))]);
  }
}

template void Rng::FillNormal<float>(float*, int);
template void Rng::FillNormal<double>(double*, int);

}  // namespace truav::random
