#include "common/eval/evaluate.h"

#include <algorithm>

#include "common/eval/step_csv.h"

namespace truav::eval {

int BatchSize(const EvalOptions& o) { return std::max(1, std::min(o.batch, o.episodes)); }

std::vector<EpisodeRecord> RunEpisodes(const sim::SimParams& params,
                                       control::Controller& controller, const EvalOptions& o,
                                       std::ostream* csv, StepAggregates* steps) {
  sim::BatchEnv::Options env_options;
  env_options.num_envs = BatchSize(o);
  env_options.seed = o.seed;
  env_options.auto_reset = false;
  env_options.initial = o.initial;
  sim::BatchEnv env(params, env_options);  // instance i starts episode i
  const int n = env.num_envs();
  for (int i = 0; i < n; ++i) controller.Reset(i);
  if (csv) *csv << StepCsvHeader() << '\n';

  std::vector<EpisodeAccumulator> acc(n);
  std::vector<EpisodeRecord> records;
  records.reserve(o.episodes);
  std::vector<double> actions(static_cast<size_t>(n) * sim::kActDim, 0.0);
  std::vector<uint8_t> was_active(n);
  uint64_t next_episode = static_cast<uint64_t>(n);
  int successes = 0;
  sim::StepResult result;
  bool stopped = false;
  while (!stopped && static_cast<int>(records.size()) < o.episodes) {
    controller.Act(env, actions.data());
    for (int i = 0; i < n; ++i) was_active[i] = env.active(i);
    env.Step(actions.data(), &result);
    for (int i = 0; i < n; ++i) {
      if (!was_active[i]) continue;
      const uint64_t id = env.episode_id(i);
      const sim::Snapshot s = env.snapshot(i);
      acc[i].Add(s);
      if (steps) steps->Add(i, s);
      if (csv && id < static_cast<uint64_t>(o.csv_episodes)) {
        WriteStepCsvRow(*csv, id, s, result.reward[i]);
      }
      if (!result.terminated[i] && !result.truncated[i]) continue;
      records.push_back(acc[i].Finish(id, result.terminated[i] != 0, params));
      successes += records.back().success;
      if (o.progress) o.progress(static_cast<int>(records.size()), successes);
      if (o.stop_early && o.stop_early(static_cast<int>(records.size()), successes)) {
        stopped = true;
        break;
      }
      acc[i].Clear();
      if (steps) steps->EndEpisode(i);
      if (next_episode < static_cast<uint64_t>(o.episodes)) {
        env.Reset(i, next_episode++);
        controller.Reset(i);
      }
    }
  }
  std::sort(records.begin(), records.end(),
            [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.episode_id < b.episode_id; });
  return records;
}

}  // namespace truav::eval
