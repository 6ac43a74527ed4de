// Batched environment step: simulation (RK4 with the configured substeps), reward and
// observation, no policy. Reported as environment steps per second (items_per_second).
#include <benchmark/benchmark.h>
#include <google/protobuf/text_format.h>

#include <cmath>

#include "common/config/load.h"
#include "common/sim/batch_env.h"
#include "tests/common/all_disturbances.h"

namespace truav::sim {
namespace {

void BM_BatchEnvStep(benchmark::State& state) {
  const int num_envs = static_cast<int>(state.range(0));
  const int substeps = static_cast<int>(state.range(1));
  const bool disturbed = state.range(2) != 0;
  auto config = config::LoadRunConfig("configs/paper.pbtxt");
  if (!config.ok()) {
    state.SkipWithError(config.message().c_str());
    return;
  }
  config::SimConfig sim = config.value().sim();
  if (substeps > 0) sim.mutable_integration()->set_substeps(substeps);
  if (disturbed && !google::protobuf::TextFormat::MergeFromString(
                       std::string("disturbances { ") + testing::kAllDisturbances + " }", &sim)) {
    state.SkipWithError("the disturbances text does not parse");
    return;
  }
  const SimParams p = MakeParams(sim);
  BatchEnv env(p, {.num_envs = num_envs, .seed = 1, .auto_reset = true});
  StepResult result;
  // A precomputed throttle pattern around hover, so instances fly, crash and reset as in
  // training, without timing the pattern itself.
  constexpr int kPatterns = 64;
  std::vector<double> actions(static_cast<size_t>(kPatterns) * num_envs * kActDim);
  for (size_t k = 0; k < actions.size(); ++k) {
    actions[k] = p.hover_action() + 0.2 * std::sin(0.37 * static_cast<double>(k));
  }
  int t = 0;
  for (auto _ : state) {
    env.Step(&actions[static_cast<size_t>(t % kPatterns) * num_envs * kActDim], &result);
    benchmark::DoNotOptimize(result.reward.data());
    ++t;
  }
  state.SetItemsProcessed(state.iterations() * num_envs);
  state.counters["substeps"] = p.substeps;
  state.counters["disturbed"] = disturbed;
}
// (instances, substeps (0 = the config's default), every disturbance on)
BENCHMARK(BM_BatchEnvStep)
    ->Args({256, 0, 0})
    ->Args({64, 0, 0})
    ->Args({1024, 0, 0})
    ->Args({256, 1, 0})
    ->Args({256, 2, 0})
    ->Args({256, 4, 0})
    ->Args({256, 0, 1})
    ->Args({1024, 0, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace truav::sim

BENCHMARK_MAIN();
