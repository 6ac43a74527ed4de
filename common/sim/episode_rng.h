// The random streams of one episode: counter-based, so that everything an episode draws is a pure
// function of (seed, episode id, stream), the same on any instance, batch size or platform.
#pragma once

#include <cstdint>

namespace truav::sim {

// SplitMix64 (Steele, Lea, Flood 2014), a few nanoseconds per draw. Stream 0 is the episode's
// initial state; every disturbance part draws from a stream of its own (Stream below), so that
// switching one part on changes nothing another part draws.
class EpisodeRng {
 public:
  EpisodeRng(uint64_t seed, uint64_t episode_id, uint64_t stream = 0)
      : state_(seed * 0x9E3779B97F4A7C15ull ^ (episode_id + 0x632BE59BD9B4E019ull) ^
               (stream * 0xD1B54A32D192ED03ull)) {
    Next();
  }
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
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

// The streams of an episode.
enum Stream : uint64_t {
  kStreamInitialState = 0,
  kStreamRandomisation = 1,
  kStreamActuators = 2,
  kStreamGusts = 3,
  kStreamSensorBias = 4,
  kStreamTurbulence = 5,    // per step
  kStreamSensorNoise = 6,   // per step
};

}  // namespace truav::sim
