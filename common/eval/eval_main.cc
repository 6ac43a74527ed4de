// truav-eval: evaluates a controller (the PID baseline or a trained policy) on many episodes of
// the tilt-rotor transition and writes summary.json, config.pbtxt, finals.csv, steps_agg.csv and
// steps.csv to --out (see common/eval/cli.h).
#include <spdlog/spdlog.h>

#include "common/eval/eval_factory.h"

int main(int argc, char** argv) {
  CLI::App app{"Evaluate a controller on the tilt-rotor transition (truav)"};
  truav::eval::EvalArgs args;
  truav::eval::AddEvalFlags(app, &args);
  CLI11_PARSE(app, argc, argv);
  if (truav::Status s = truav::eval::ValidateEvalArgs(args); !s.ok()) {
    spdlog::error("{}", s.message());
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(args.log_level));
  if (truav::Status s = truav::eval::RunEval(args, truav::eval::MakeEvalController); !s.ok()) {
    spdlog::error("{}", s.message());
    return 1;
  }
  return 0;
}
