// The minimum run time of a benchmark: `seconds`, or TRUAV_BENCH_MIN_TIME (in seconds) when it is
// set. The ctest smoke runs of the benchmarks (label "bench") set it small, so every benchmark
// stays building and running without the suite paying for the measurement.
#pragma once

#include <cstdlib>

namespace truav::testing {

inline double BenchMinTime(double seconds) {
  const char* s = std::getenv("TRUAV_BENCH_MIN_TIME");
  if (s == nullptr || *s == '\0') return seconds;
  const double v = std::atof(s);
  return v > 0 ? v : seconds;
}

}  // namespace truav::testing
