// Runs a controller on many episodes of the batched environment and measures each one.
#pragma once

#include <functional>
#include <ostream>
#include <vector>

#include "common/control/controller.h"
#include "common/eval/episode_stats.h"
#include "common/eval/tables.h"

namespace truav::eval {

struct EvalOptions {
  int episodes = 1000;  // >= 1
  uint64_t seed = 0;    // initial states are a pure function of (seed, episode id)
  sim::InitialMode initial = sim::InitialMode::kRandom;
  int batch = 64;        // instances stepped at once (>= 1); results do not depend on it
  int csv_episodes = 0;  // episodes 0 .. csv_episodes-1 go to the CSV, if one is given
  // Called after each finished episode with (episodes done, successes so far); may be empty.
  std::function<void(int, int)> progress;
  // Called after each finished episode with (episodes done, successes so far); when it returns
  // true the run stops there and returns the episodes finished so far. May be empty.
  std::function<bool(int, int)> stop_early;
};

// Runs episodes 0 .. episodes-1, each from its initial state until termination or step_limit,
// with `controller` (built for min(batch, episodes) instances). Writes the CSV header and rows to
// `csv` when it is not null, and adds every step of every episode to `steps` when it is not null.
// Returns one record per episode, ordered by episode id (fewer than `episodes` only when
// options.stop_early stopped the run).
std::vector<EpisodeRecord> RunEpisodes(const sim::SimParams& params,
                                       control::Controller& controller, const EvalOptions& options,
                                       std::ostream* csv, StepAggregates* steps = nullptr);

// The number of instances RunEpisodes uses for these options.
int BatchSize(const EvalOptions& options);

}  // namespace truav::eval
