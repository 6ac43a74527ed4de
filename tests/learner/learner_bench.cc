// Speed of the learning core (Eigen is built with EIGEN_DONT_PARALLELIZE).
//   PPO update: batch 16384, minibatch 4096, 10 epochs, paper shapes (12-128-128-4 and
//   12-128-128-1), with learn.update_threads 1 and 2; counter sample_epochs/s (target >= 150,000
//   on one thread), measured in wall time.
//   Policy inference at batch 256, sampled and deterministic; counter samples/s (>= 1,000,000).
//   A rollout of the paper's policy on 64 environments for 200 steps (EnvSource::Collect, the
//   rollout the actor runs too); counter env_steps/s.
#include <benchmark/benchmark.h>

#include "common/config/load.h"
#include "common/sim/params.h"
#include "learner/env_source.h"
#include "learner/learner.h"
#include "tests/common/bench_time.h"

using truav::testing::BenchMinTime;

namespace truav::learner {
namespace {

config::LearnConfig PaperLearnConfig() {
  auto c = config::LoadRunConfig("configs/paper.pbtxt", {"learn"});
  if (!c.ok()) std::abort();
  return c.value().learn();
}

SegmentBatch RandomBatch(int segments, int steps, random::Rng& rng) {
  SegmentBatch b;
  b.Resize(segments, steps);
  rng.FillNormal(b.obs.data(), static_cast<int>(b.obs.size()));
  rng.FillNormal(b.actions.data(), static_cast<int>(b.actions.size()));
  rng.FillNormal(b.reward.data(), b.rows());
  for (int k = 0; k < b.rows(); ++k) {
    b.log_prob[k] = -4.0 + 0.1 * rng.Uniform();
    b.terminated[k] = rng.Uniform() < 0.01;
    b.truncated[k] = !b.terminated[k] && rng.Uniform() < 0.005;
  }
  rng.FillNormal(b.final_obs.data(), static_cast<int>(b.final_obs.size()));
  rng.FillNormal(b.last_obs.data(), static_cast<int>(b.last_obs.size()));
  return b;
}

void BM_PpoUpdate(benchmark::State& state) {
  config::LearnConfig c = PaperLearnConfig();
  c.set_epochs(10);
  c.set_num_minibatches(4);
  c.set_update_threads(static_cast<int>(state.range(0)));
  Learner learner(c);
  random::Rng rng(7);
  const SegmentBatch b = RandomBatch(64, 256, rng);  // 16384 rows, minibatches of 4096
  for (auto _ : state) {
    auto stats = learner.Update(b);
    benchmark::DoNotOptimize(stats);
  }
  state.counters["sample_epochs/s"] = benchmark::Counter(
      static_cast<double>(b.rows()) * c.epochs() * state.iterations(), benchmark::Counter::kIsRate);
}
// Arg: learn.update_threads. Wall time (UseRealTime) so that the threads' speed-up shows.
BENCHMARK(BM_PpoUpdate)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(BenchMinTime(3.0))
    ->UseRealTime();

void BM_PolicyAct(benchmark::State& state) {
  Learner learner(PaperLearnConfig());
  policy::Policy policy = learner.policy();
  const int n = 256;
  random::Rng rng(3);
  std::vector<double> obs(n * policy::kObsDim), actions(n * policy::kActDim), log_prob(n);
  rng.FillNormal(obs.data(), static_cast<int>(obs.size()));
  for (auto _ : state) {
    policy.Act(obs.data(), n, rng, actions.data(), log_prob.data());
    benchmark::DoNotOptimize(actions.data());
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PolicyAct)->MinTime(BenchMinTime(2.0));

void BM_PolicyMean(benchmark::State& state) {
  Learner learner(PaperLearnConfig());
  policy::Policy policy = learner.policy();
  const int n = 256;
  random::Rng rng(3);
  std::vector<double> obs(n * policy::kObsDim), actions(n * policy::kActDim);
  rng.FillNormal(obs.data(), static_cast<int>(obs.size()));
  for (auto _ : state) {
    policy.Mean(obs.data(), n, actions.data());
    benchmark::DoNotOptimize(actions.data());
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PolicyMean)->MinTime(BenchMinTime(2.0));

void BM_EnvSourceCollect(benchmark::State& state) {
  auto c = config::LoadRunConfig("configs/paper.pbtxt", {"sim", "learn"});
  if (!c.ok()) std::abort();
  Learner learner(c.value().learn());
  const int envs = 64, steps = 200;
  EnvSource source(sim::MakeParams(c.value().sim()), envs, steps, 1, 2);
  SegmentBatch batch;
  for (auto _ : state) {
    if (!source.Collect(learner.policy(), &batch).ok()) std::abort();
    benchmark::DoNotOptimize(batch.reward.data());
  }
  state.counters["env_steps/s"] = benchmark::Counter(
      static_cast<double>(envs) * steps * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EnvSourceCollect)->Unit(benchmark::kMillisecond)->MinTime(BenchMinTime(3.0));

}  // namespace
}  // namespace truav::learner

BENCHMARK_MAIN();
