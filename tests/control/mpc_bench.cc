// The model-predictive controller's cost per control step: one re-plan (samples x horizon
// simulator steps per iteration) from a start of Table 2, with the plan warm-started as in an
// episode. Reported as control steps per second (items_per_second) and simulator steps per
// second (the counter sim_steps_per_s).
#include <benchmark/benchmark.h>

#include "common/config/load.h"
#include "common/control/mpc_controller.h"
#include "tests/common/bench_time.h"

namespace truav::control {
namespace {

void BM_MpcControlStep(benchmark::State& state) {
  auto config = config::LoadRunConfig("configs/paper.pbtxt");
  auto control = config::ControlSection(config::RunConfig(), "defaults");
  if (!config.ok() || !control.ok()) {
    state.SkipWithError("configs/paper.pbtxt or the control defaults do not load");
    return;
  }
  const sim::SimParams p = sim::MakeParams(config.value().sim());
  MpcOptions o = MpcOptionsFromConfig(control.value().mpc());
  if (state.range(0) > 0) o.samples = static_cast<int>(state.range(0));
  if (state.range(1) > 0) o.horizon_steps = static_cast<int>(state.range(1));
  MpcController mpc(p, o, 1);
  sim::BatchEnv env(p, {.num_envs = 1, .seed = 0, .auto_reset = false});
  const sim::InstanceState start = env.instance_state(0);
  for (auto _ : state) benchmark::DoNotOptimize(mpc.ActOne(0, 0, start));
  state.SetItemsProcessed(state.iterations());
  state.counters["samples"] = o.samples;
  state.counters["horizon_steps"] = o.horizon_steps;
  state.counters["sim_steps_per_s"] =
      benchmark::Counter(static_cast<double>(mpc.rollout_steps()), benchmark::Counter::kIsRate);
}
// (samples, horizon_steps); 0 = the schema's default.
BENCHMARK(BM_MpcControlStep)
    ->Args({0, 0})
    ->Args({128, 0})
    ->Args({512, 0})
    ->Args({0, 20})
    ->Args({0, 80})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(testing::BenchMinTime(2.0));

}  // namespace
}  // namespace truav::control

BENCHMARK_MAIN();
