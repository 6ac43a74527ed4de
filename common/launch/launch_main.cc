// truav-launch: starts the learner and N actors of a run (see launch.h).
//   truav-launch --config C --run-dir D [--actors N] [--domain D] [--tag T]
//                [--resume | --init-from CKPT]
//                [--secure] [--log-level L]
// Exit: the learner's exit code; 1 when the run cannot start; CLI11's non-zero code for bad
// flags.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/launch/launch.h"
#include "common/proc/process.h"

int main(int argc, char** argv) {
  CLI::App app{
      "truav-launch: runs a distributed truav training (learner + actors) in a run "
      "directory"};
  truav::launch::LaunchOptions o;
  app.add_option("--config", o.config_path, "run config (.pbtxt)")->required();
  app.add_option("--run-dir", o.run_dir, "run directory (config.pbtxt, checkpoint, metrics, logs)")
      ->required();
  app.add_option("--actors", o.actors, "actor processes (default or 0: cores - 1, at least 1)")
      ->check(CLI::Range(0, truav::launch::kMaxActors));
  app.add_option("--domain", o.domain, "DDS domain id (overrides dist.domain_id)");
  app.add_option("--tag", o.tag, "run tag (overrides dist.run_tag)");
  app.add_flag("--resume", o.resume, "continue from <run-dir>/checkpoint.bin");
  app.add_option(
      "--init-from", o.init_from,
      "start the learner from this learner checkpoint (a warm start; not with --resume)");
  app.add_flag("--record-segments", o.record_segments,
               "learner: record every segment used in <run-dir>/segments.csv");
  app.add_flag("--secure", o.secure,
               "DDS Security: identities in <run-dir>/security (kept on --resume), "
               "authenticated and encrypted traffic, per-process topic permissions");
  app.add_option("--log-level", o.log_level,
                 "trace, debug, info, warn, error, off (all processes)");
  CLI11_PARSE(app, argc, argv);
  truav::Status s = truav::proc::SetLogLevel(o.log_level);
  if (!s.ok()) {
    spdlog::error("{}", s.message());
    return 2;
  }
  return truav::launch::RunLaunch(o);
}
