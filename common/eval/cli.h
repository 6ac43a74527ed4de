// truav-eval's command line: flags, their validation and the run itself, apart from main() so
// that tests can drive them without spawning the program.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "common/control/controller.h"
#include "common/data_files.h"
#include "common/sim/params.h"
#include "common/status.h"

namespace truav::eval {

struct EvalArgs {
  std::string controller = "pid";  // "pid", "mpc", or "policy" (set by --policy)
  std::string policy_path;         // --policy: a policy file or a learner checkpoint
  std::string config_path = DataFilePath("configs/paper.pbtxt");  // a copy of configs/paper.pbtxt
  int episodes = 1000;
  uint64_t seed = 0;
  std::string initial = "random";  // "random" (Table 2) or "level"
  double mass_scale = 1.0;
  double wheelbase_scale = 1.0;
  std::string tilt_schedule;  // empty: the config's; else linear|power|sine|quadratic
  std::string out_dir;        // required
  bool force = false;         // allow a non-empty out_dir (files are replaced)
  int csv_episodes = 100;     // episodes written to steps.csv (0: no CSV)
  int batch = 64;
  bool plot = false;  // run deploy/plot_eval.py on the CSV
  std::string python = "/usr/bin/python3";
  std::string plot_script = DataFilePath("plot_eval.py");
  std::string log_level = "info";
};

// Registers every flag of truav-eval on `app`, bound to the fields of `args` (which must outlive
// the parse).
void AddEvalFlags(CLI::App& app, EvalArgs* args);

// Checks the values CLI11 cannot: ranges, names, and that --out is absent or empty (or --force).
// Returns an error naming the flag and the bad value. Reads the filesystem, writes nothing.
Status ValidateEvalArgs(const EvalArgs& args);

// The scenario the flags select (tilt schedule already validated).
sim::Scenario ScenarioFromArgs(const EvalArgs& args);

// Builds the controller `args` names for `num_envs` instances, or an error. `control` is the
// config's control section with its defaults filled (config::ControlSection).
using ControllerFactory = std::function<StatusOr<std::unique_ptr<control::Controller>>(
    const EvalArgs& args, const sim::SimParams& params, const config::ControlConfig& control,
    int num_envs)>;

// The classical controllers of common/control ("pid", "mpc" with control.mpc's options); an
// error for any other name. Learned policies are built by the learner library's factory, which
// falls back to this one.
StatusOr<std::unique_ptr<control::Controller>> MakeController(const EvalArgs& args,
                                                              const sim::SimParams& params,
                                                              const config::ControlConfig& control,
                                                              int num_envs);

// Validates, loads the config, runs the evaluation and writes summary.json, config.pbtxt,
// finals.csv and steps_agg.csv (every episode, common/eval/tables.h), steps.csv (the first
// --csv-episodes episodes) and plot.png (with --plot) into args.out_dir. Logs progress through
// spdlog.
Status RunEval(const EvalArgs& args, const ControllerFactory& factory = MakeController);

}  // namespace truav::eval
