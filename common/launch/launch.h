// truav-launch's logic: one learner and N actors of a run as child processes (proc::Supervisor),
// each logging to <run-dir>/logs/<name>.log; the learner's log is echoed to stdout; an actor that
// dies is restarted; SIGINT/SIGTERM stops the learner first (it writes its final checkpoint),
// then the actors. With --secure every child joins with its own DDS Security identity.
#pragma once

#include <optional>
#include <string>

namespace truav::launch {

inline constexpr int kMaxActors = 256;

struct LaunchOptions {
  std::string config_path;
  std::string run_dir;
  int actors = 0;                  // in [0, kMaxActors]; 0 = DefaultActorCount()
  std::optional<int> domain;       // overrides dist.domain_id
  std::optional<std::string> tag;  // overrides dist.run_tag
  bool resume = false;
  // A learner checkpoint the new run's learner starts from (truav-learner --init-from); not with
  // resume.
  std::string init_from;
  bool record_segments = false;  // passed to the learner (audit file, for tests)
  // DDS Security: identities in <run-dir>/security (made, or kept on resume) and a <Security>
  // block added to each child's CYCLONEDDS_URI (launch_security.h, docs/security.md).
  bool secure = false;
  std::string log_level = "info";
  std::string learner_bin, actor_bin;  // empty = DefaultExecutable(...)
};

// Cores - 1, at least 1.
int DefaultActorCount();

// The path of a truav program: next to the running executable (every truav program is in one
// folder: build/bin in a build, bin/ of an install); the bare name when it is not there.
std::string DefaultExecutable(const std::string& name);

// Runs the launch; returns the process exit code: the learner's (128 + signal if it was killed),
// or 1 when the run cannot start (bad config, run directory problems; the message is logged).
// Blocks SIGINT and SIGTERM in the calling thread (children start with them unblocked).
int RunLaunch(const LaunchOptions& options);

}  // namespace truav::launch
