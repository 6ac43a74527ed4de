// The exported policy header's forward pass (truav-export, common/policy/export.h) on one core: one
// call of Throttles per iteration, ns per call, for the committed policy tests/data/policy.bin
// (the paper's network, 12-128-128-4). Observations cycle through 256 recorded-like values so
// that the branch predictor does not see one input only.
#include <benchmark/benchmark.h>

#include <vector>

#include "tests/common/bench_time.h"
#include "truav_test_policy.h"

using truav::testing::BenchMinTime;

namespace {

void BM_ExportedThrottles(benchmark::State& state) {
  std::vector<float> obs(256 * truav_test_policy::kObsDim);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = 0.01f * static_cast<float>(i % 97) - 0.4f;
  float throttle[truav_test_policy::kMotors];
  size_t k = 0;
  for (auto _ : state) {
    truav_test_policy::Throttles(&obs[(k++ % 256) * truav_test_policy::kObsDim], throttle);
    benchmark::DoNotOptimize(throttle);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_ExportedThrottles)->MinTime(BenchMinTime(1.0));

}  // namespace

BENCHMARK_MAIN();
