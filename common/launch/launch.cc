#include "common/launch/launch.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "common/config/load.h"
#include "common/dds/config.h"
#include "common/launch/launch_security.h"
#include "common/proc/process.h"
#include "common/proc/supervisor.h"

namespace truav::launch {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Echoes the complete lines appended to a file since the last call.
class LogTail {
 public:
  explicit LogTail(std::string path) : path_(std::move(path)) {}
  void Echo() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) return;
    in.seekg(offset_);
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // partial last line: read it again next time
      offset_ += static_cast<std::streamoff>(line.size()) + 1;
      std::fprintf(stdout, "learner: %s\n", line.c_str());
    }
    std::fflush(stdout);
  }

 private:
  std::string path_;
  std::streamoff offset_ = 0;
};

int ExitCode(const proc::ChildEvent& e) { return e.signaled ? 128 + e.signal : e.exit_code; }

std::string Describe(const proc::ChildEvent& e) {
  return e.signaled ? "killed by signal " + std::to_string(e.signal)
                    : "exited with code " + std::to_string(e.exit_code);
}

}  // namespace

int DefaultActorCount() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 1 ? static_cast<int>(n) - 1 : 1;
}

std::string DefaultExecutable(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path sibling = self.parent_path() / name;
    if (fs::exists(sibling, ec)) return sibling.string();
  }
  // Not found: the bare name, so that the error names the program (exec searches no PATH).
  return name;
}

namespace {

// What a run starts from once its config is prepared.
struct PreparedRun {
  config::RunConfig config;  // merged, with the domain and tag the run really uses
  proc::RunIdentity identity;
  int actors = 1;
  std::string config_copy;  // <run-dir>/config.pbtxt, which every child reads
  std::string init_from;    // absolute, or empty
  fs::path logs;            // <run-dir>/logs
};

// Checks the flags, loads the config and settles the run's domain and tag, makes the run dir,
// asks the learner whether it accepts the run dir (truav-learner --check), and writes the merged
// config.pbtxt. Nothing in the run dir changes before the learner has accepted it.
StatusOr<PreparedRun> PrepareConfig(const LaunchOptions& o) {
  // The flags first: the run dir is used below (its name gives the run tag).
  if (o.run_dir.empty()) {
    return Status::InvalidArgument(
        "--run-dir: must not be empty (it would write into the current directory)");
  }
  if (o.actors < 0 || o.actors > kMaxActors) {
    return Status::InvalidArgument(
        "--actors: must be in [1, {}], or 0 for one per spare core (got {})", kMaxActors, o.actors);
  }
  PreparedRun p;
  ASSIGN_OR_RETURN(p.config, config::LoadRunConfig(o.config_path, {"sim", "learn", "dist"}));
  if (!o.tag && p.config.dist().run_tag() == proc::kAutoRunTag) {
    // A tag of this run's own, kept in its config.pbtxt below. A resume keeps the tag the run
    // already has, so that actors started for it elsewhere find the learner again.
    std::string tag = proc::DeriveRunTag(o.run_dir);
    const fs::path kept = fs::path(o.run_dir) / "config.pbtxt";
    std::error_code ec;
    if (o.resume && fs::exists(kept, ec)) {
      StatusOr<config::RunConfig> before = config::LoadRunConfig(kept.string(), {"dist"});
      if (before.ok() && before.value().dist().run_tag() != proc::kAutoRunTag) {
        tag = before.value().dist().run_tag();
      }
    }
    p.config.mutable_dist()->set_run_tag(tag);
  }
  ASSIGN_OR_RETURN(p.identity, proc::ResolveRun(p.config.dist(), o.domain, o.tag));
  // The run's config.pbtxt records the domain and tag the run really uses (flags included), so
  // that truav-monitor --run-dir and a resume from that config find it.
  p.config.mutable_dist()->set_domain_id(p.identity.domain_id);
  p.config.mutable_dist()->set_run_tag(p.identity.run_tag);
  p.actors = o.actors > 0 ? o.actors : DefaultActorCount();
  {
    // Each actor makes envs_per_actor segments per policy version; an iteration uses num_envs.
    const int64_t per_actor = p.config.dist().envs_per_actor();
    const int64_t made = int64_t{p.actors} * per_actor;
    const int64_t used = p.config.learn().num_envs();
    if (made > used) {
      spdlog::warn(
          "{} actors x {} environments (dist.envs_per_actor) make {} segments per policy "
          "version, but an iteration uses learn.num_envs = {}: about {:.0f}% of them "
          "will be dropped as stale. Use --actors {} or raise learn.num_envs to {}.",
          p.actors, per_actor, made, used,
          100.0 * static_cast<double>(made - used) / static_cast<double>(made),
          std::max<int64_t>(1, used / per_actor), made);
    }
  }
  const fs::path dir(o.run_dir);
  p.logs = dir / "logs";
  std::error_code ec;
  fs::create_directories(p.logs, ec);
  if (ec) return Status::Unavailable("{}: cannot create: {}", p.logs.string(), ec.message());
  p.init_from =
      o.init_from.empty() ? "" : fs::absolute(o.init_from, ec).lexically_normal().string();
  {
    // Refuse what the learner would refuse (a checkpoint to resume that is missing or unreadable,
    // a checkpoint already there without --resume, --resume with --init-from) before anything in
    // the run dir changes: the learner program decides (--check touches nothing).
    const std::string learner_bin =
        o.learner_bin.empty() ? DefaultExecutable("truav-learner") : o.learner_bin;
    std::vector<std::string> argv{learner_bin, "--check", "--config",    o.config_path,
                                  "--run-dir", o.run_dir, "--log-level", "error"};
    if (o.resume) argv.push_back("--resume");
    if (!p.init_from.empty()) argv.insert(argv.end(), {"--init-from", p.init_from});
    StatusOr<int> checked = proc::RunToCompletion(argv);
    if (!checked.ok() || checked.value() != 0) {
      return Status::InvalidArgument(
          "{}: the learner refuses to {} this run{}", o.run_dir,
          o.resume ? "resume" : (p.init_from.empty() ? "start" : "warm-start"),
          checked.ok() ? " (see its message above)" : ": " + checked.message());
    }
  }
  // The config used, merged over its base chain, next to the results; written atomically, so a
  // full disk or a crash leaves the previous copy whole.
  p.config_copy = (dir / "config.pbtxt").string();
  RETURN_IF_ERROR(WriteFileAtomically(
      p.config_copy, "# The merged config of this run (written by truav-launch from " +
                         o.config_path + ").\n" +
                         (p.init_from.empty()
                              ? ""
                              : "# Its learner started from " + p.init_from + " (--init-from).\n") +
                         config::ToText(p.config)));
  return p;
}

// With --secure, the identities of every child (made, or kept on resume): each joins with
// CYCLONEDDS_URI=<base>,<its Security block>. None without.
StatusOr<std::optional<RunSecurity>> PrepareSecurity(const LaunchOptions& o, const PreparedRun& p) {
  if (!o.secure) return std::optional<RunSecurity>();
  std::vector<std::string> names{"learner", "monitor"};
  for (int i = 0; i < p.actors; ++i) names.push_back("actor-" + std::to_string(i));
  ASSIGN_OR_RETURN(RunSecurity made,
                   RunSecurity::Prepare(o.run_dir, p.identity.domain_id, p.identity.run_tag, names,
                                        dds::BaseConfigUri(), (p.logs / "security.log").string()));
  spdlog::info(
      "truav-launch: DDS Security on, identities in {}; a monitor joins with "
      "CYCLONEDDS_URI='{}'",
      made.dir(), made.UriFor("monitor"));
  return std::optional<RunSecurity>(std::move(made));
}

// Starts the learner and the actors, echoes the learner's log, restarts actors that die, and on
// SIGINT/SIGTERM stops the learner first (its final checkpoint), then the actors. The learner's
// exit code (128 + signal when killed), or 1 when a child cannot start.
int Supervise(const LaunchOptions& o, const PreparedRun& p,
              const std::optional<RunSecurity>& security) {
  const fs::path& logs = p.logs;
  const std::string& config_copy = p.config_copy;
  const std::string& init_from = p.init_from;
  const int actors = p.actors;
  const std::string domain = std::to_string(p.identity.domain_id);
  const std::string& tag = p.identity.run_tag;
  auto secure_env = [&](const std::string& name) {
    return security ? std::vector<std::string>{"CYCLONEDDS_URI=" + security->UriFor(name)}
                    : std::vector<std::string>{};
  };

  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  proc::Supervisor supervisor;
  proc::ChildSpec learner{
      "learner",
      {o.learner_bin.empty() ? DefaultExecutable("truav-learner") : o.learner_bin, "--config",
       config_copy, "--run-dir", o.run_dir, "--domain", domain, "--tag", tag, "--log-level",
       o.log_level},
      (logs / "learner.log").string(),
      false,
      secure_env("learner")};
  if (o.resume) learner.argv.push_back("--resume");
  if (!init_from.empty()) learner.argv.insert(learner.argv.end(), {"--init-from", init_from});
  if (o.record_segments) learner.argv.push_back("--record-segments");
  StatusOr<pid_t> pid = supervisor.Start(learner);
  if (!pid.ok()) {
    spdlog::error("starting the learner: {}", pid.message());
    return 1;
  }
  spdlog::info("truav-launch: run dir {}, domain {}, tag {}; learner pid {}", o.run_dir, domain,
               tag, pid.value());
  std::vector<std::string> actor_names;
  for (int i = 0; i < actors; ++i) {
    proc::ChildSpec a{"actor-" + std::to_string(i),
                      {o.actor_bin.empty() ? DefaultExecutable("truav-actor") : o.actor_bin,
                       "--config", config_copy, "--actor-id", std::to_string(i), "--domain", domain,
                       "--tag", tag, "--log-level", o.log_level},
                      (logs / ("actor-" + std::to_string(i) + ".log")).string(),
                      true,
                      secure_env("actor-" + std::to_string(i))};
    pid = supervisor.Start(a);
    if (!pid.ok()) {
      spdlog::error("starting {}: {}", a.name, pid.message());
      supervisor.Stop({}, SIGTERM, 10s);
      return 1;
    }
    spdlog::info("{} pid {}", a.name, pid.value());
    actor_names.push_back(a.name);
  }

  LogTail tail((logs / "learner.log").string());
  int exit_code = -1;
  while (exit_code < 0) {
    timespec wait{0, 200'000'000};  // the supervisor is polled between signals
    const int sig = sigtimedwait(&stop_signals, nullptr, &wait);
    tail.Echo();
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::info("signal {}: stopping the learner (final checkpoint), then the actors", sig);
      for (const proc::ChildEvent& e : supervisor.Stop({"learner"}, SIGTERM, 60s)) {
        exit_code = ExitCode(e);
      }
      if (exit_code < 0) exit_code = 0;
      break;
    }
    for (const proc::ChildEvent& e : supervisor.Poll()) {
      if (e.name == "learner") {
        spdlog::info("learner {}", Describe(e));
        exit_code = ExitCode(e);
      } else if (e.restarted) {
        spdlog::warn("{} {}; restarted (pid {})", e.name, Describe(e), e.new_pid);
      } else {
        spdlog::error("{} {}; not restarted (restart limit)", e.name, Describe(e));
      }
    }
  }
  tail.Echo();
  supervisor.Stop(actor_names, SIGTERM, 10s);
  spdlog::info("truav-launch: done (exit code {}); logs in {}", exit_code, logs.string());
  return exit_code;
}

}  // namespace

int RunLaunch(const LaunchOptions& o) {
  StatusOr<PreparedRun> run = PrepareConfig(o);
  if (!run.ok()) {
    spdlog::error("{}", run.message());
    return 1;
  }
  StatusOr<std::optional<RunSecurity>> security = PrepareSecurity(o, run.value());
  if (!security.ok()) {
    spdlog::error("{}", security.message());
    return 1;
  }
  return Supervise(o, run.value(), security.value());
}

}  // namespace truav::launch
