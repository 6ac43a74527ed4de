// truav-feasibility: whether failed starts can be flown at all. For each start (the failures of
// a finals.csv, a list of episode ids, or the failures of a controller flown here) it searches
// the whole episode's throttle sequence open-loop around that controller's own and writes
// feasibility.csv (saved or not, the margin to each success bound, the budget used) and
// sequences.csv (the saving sequences) to --out (see common/eval/feasibility_cli.h).
#include <spdlog/spdlog.h>

#include "common/eval/eval_factory.h"
#include "common/eval/feasibility_cli.h"

int main(int argc, char** argv) {
  CLI::App app{"Search whether starts of the tilt-rotor transition can be flown (truav)"};
  truav::eval::FeasibilityArgs args;
  truav::eval::AddFeasibilityFlags(app, &args);
  CLI11_PARSE(app, argc, argv);
  if (truav::Status s = truav::eval::ValidateFeasibilityArgs(args); !s.ok()) {
    spdlog::error("{}", s.message());
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(args.eval.log_level));
  if (truav::Status s = truav::eval::RunFeasibility(args, truav::eval::MakeEvalController);
      !s.ok()) {
    spdlog::error("{}", s.message());
    return 1;
  }
  return 0;
}
