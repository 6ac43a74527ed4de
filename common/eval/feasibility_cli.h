// truav-feasibility's command line: which starts to search (a policy's failures from its
// finals.csv, a list of episode ids, or the failures of a controller flown here), the initial
// sequences (that controller's own), and the search of common/control/feasibility.h on each,
// written to feasibility.csv (one row per start) and sequences.csv (the saving sequences).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/eval/cli.h"
#include "common/eval/episode_stats.h"

namespace truav::eval {

struct FeasibilityArgs {
  // --config, --seed, --initial, --controller, --policy, --batch, --out, --force, --log-level
  // and the scenario flags, as truav-eval reads them (episodes: below).
  EvalArgs eval;
  std::string finals_path;    // --finals: search the failed episodes of this finals.csv
  std::vector<uint64_t> ids;  // --ids: search these episodes
  int episodes = 1000;        // otherwise: fly episodes 0 .. episodes-1 and search the failures
  bool all = false;           // search the successes too
};

void AddFeasibilityFlags(CLI::App& app, FeasibilityArgs* args);

// Checks what CLI11 cannot (as ValidateEvalArgs, and at most one of --finals and --ids).
Status ValidateFeasibilityArgs(const FeasibilityArgs& args);

// The episode ids whose `success` column is 0 in a finals.csv (common/eval/tables.h), in file
// order; an error naming the file and line where it is not one.
StatusOr<std::vector<uint64_t>> FailedEpisodes(const std::string& finals_path);

// Flies `controller` (built for min(batch, ids) instances) on episodes `ids` of `options` and
// returns, per id, the actions it took (max_steps x kActDim; after a crash its last action
// repeated) and its record.
struct Flown {
  std::vector<double> actions;
  EpisodeRecord record;
};
std::vector<Flown> FlyRecorded(const sim::SimParams& params, control::Controller& controller,
                               uint64_t seed, sim::InitialMode initial,
                               const std::vector<uint64_t>& ids, int batch);

// Validates, loads the config, picks the starts, searches each and writes feasibility.csv,
// sequences.csv and config.pbtxt into args.eval.out_dir.
Status RunFeasibility(const FeasibilityArgs& args, const ControllerFactory& factory);

}  // namespace truav::eval
