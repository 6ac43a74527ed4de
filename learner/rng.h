// The learner's explicit random number generator: xoshiro256++ (Blackman & Vigna), seeded by
// splitmix64. Its whole state is four 64-bit words, so it saves and restores exactly; the same
// seed gives the same numbers on every platform (no std distributions). Not thread-safe: give
// each thread its own.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace truav::learner {

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0) { Seed(seed); }
  void Seed(uint64_t seed);

  uint64_t NextU64() {
    const uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1) from 53 bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n), n >= 1 (Lemire's multiply-shift; bias below 2^-32 for n < 2^32).
  uint32_t Below(uint32_t n) {
    return static_cast<uint32_t>(((NextU64() >> 32) * static_cast<uint64_t>(n)) >> 32);
  }
  // n standard normal samples by Box-Muller, generated in pairs (an odd n discards the spare,
  // so no hidden state is left between calls).
  template <class T>
  void FillNormal(T* out, int n);
  // Fisher-Yates shuffle.
  void Shuffle(std::vector<int>& v);

  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s; }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  State s_;
};

}  // namespace truav::learner
