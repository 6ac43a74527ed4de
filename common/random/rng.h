// truav's random numbers, one unit for every process: the splitmix64 mixer, the seed derivation
// built on it, the counter-based streams of an episode (episode_rng.h) and the learner's and
// actors' generator below. Every generator gives the same numbers on every platform (no std
// distributions).
//
// Rng: xoshiro256++ (Blackman & Vigna), seeded by splitmix64. Its whole state is four 64-bit words,
// so it saves and restores exactly; the same seed gives the same numbers on every platform (no std
// distributions). Not thread-safe: give each thread its own.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace truav::random {

inline constexpr uint64_t kGolden64 = 0x9E3779B97F4A7C15ull;

// The splitmix64 output function (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
inline uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// One splitmix64 step: advances `state` by the golden gamma and returns the mixed value.
inline uint64_t SplitMix64(uint64_t& state) { return Mix64(state += kGolden64); }

// An independent seed for (seed, a, b), e.g. (run seed, actor id, purpose): the seeds of the
// generators of different actors and purposes.
inline uint64_t DeriveSeed(uint64_t seed, uint64_t a, uint64_t b) {
  return Mix64(seed ^ (a * kGolden64) ^ (b * 0xBF58476D1CE4E5B9ull));
}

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

}  // namespace truav::random
