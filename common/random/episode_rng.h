// The random streams of one episode: counter-based, so that everything an episode draws is a pure
// function of (seed, episode id, stream), the same on any instance, batch size or platform.
#pragma once

#include <cstdint>

#include "common/random/rng.h"

namespace truav::random {

// SplitMix64 (Steele, Lea, Flood 2014), a few nanoseconds per draw. The simulator gives each use a
// stream of its own (sim::Stream), so that switching one disturbance on changes nothing another
// draws.
class EpisodeRng {
 public:
  EpisodeRng(uint64_t seed, uint64_t episode_id, uint64_t stream = 0)
      : state_(seed * kGolden64 ^ (episode_id + 0x632BE59BD9B4E019ull) ^
               (stream * 0xD1B54A32D192ED03ull)) {
    Next();
  }
  uint64_t Next() { return SplitMix64(state_); }
  // Uniform in [-1, 1) from 53 random bits (the same on every platform, unlike std
  // distributions).
  double UniformSym() { return static_cast<double>(Next() >> 11) * 0x1.0p-52 - 1.0; }
  // Uniform in [0, 1).
  double Uniform01() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // A standard normal draw (StdNormal).
  double Normal();
  uint64_t state() const { return state_; }
  void set_state(uint64_t s) { state_ = s; }

 private:
  uint64_t state_;
};

// Standard normal from 64 random bits by the inverse CDF: a table of 4097 quantiles, linear in
// between (so the tails stop at +-3.7 sigma), rescaled to variance exactly 1. About 2 ns; the same
// numbers on every platform.
double StdNormal(uint64_t bits);

inline double EpisodeRng::Normal() { return StdNormal(Next()); }

}  // namespace truav::random
