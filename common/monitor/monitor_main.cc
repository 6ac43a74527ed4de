// truav-monitor: a live table of a run (actors alive, env steps/s, policy versions and lag,
// returns, losses, every reject counter, and why the learner waits when it does), or with --once
// one JSON snapshot (see monitor.h).
//   truav-monitor [--domain D] [--tag T] [--run-dir R] [--once] [--wait-s S] [--refresh-s S]
// With --run-dir of a secured run (truav-launch --secure) it joins with the run's monitor
// identity (<run-dir>/security/monitor.xml added to CYCLONEDDS_URI).
// Exit 0; 1 when DDS cannot be joined; CLI11's non-zero code for bad flags.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "common/config/load.h"
#include "common/dds/dds.h"
#include "common/monitor/monitor.h"
#include "common/proc/process.h"

using namespace truav;

int main(int argc, char** argv) {
  CLI::App app{"truav-monitor: watches a distributed truav run over DDS"};
  int domain = 0;
  std::string tag = "truav", log_level = "warn", run_dir;
  bool once = false;
  double wait_s = 5, refresh_s = 1, actor_timeout_s = 10;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  auto* tag_opt = app.add_option("--tag", tag, "run tag");
  auto* domain_opt = app.get_option("--domain");
  app.add_option("--run-dir", run_dir,
                 "a run directory of truav-launch: domain and tag from its config.pbtxt (the "
                 "flags override them)");
  app.add_flag("--once", once, "print one JSON snapshot and exit");
  app.add_option("--wait-s", wait_s,
                 "--once: listen at most this long (stops early once the learner's metrics and "
                 "every actor's status are seen)")
      ->check(CLI::PositiveNumber);
  app.add_option("--refresh-s", refresh_s, "table refresh period")->check(CLI::PositiveNumber);
  app.add_option("--actor-timeout-s", actor_timeout_s,
                 "an actor without status for this long is shown as not alive")
      ->check(CLI::PositiveNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  CLI11_PARSE(app, argc, argv);

  Status s = proc::SetLogLevel(log_level);
  if (!s.ok()) return proc::Fail(s.message());
  const std::atomic<bool>& stop = proc::InstallStopSignals();
  if (!run_dir.empty()) {
    const std::string path = (std::filesystem::path(run_dir) / "config.pbtxt").string();
    StatusOr<config::RunConfig> c = config::LoadRunConfig(path, {"dist"});
    if (!c.ok()) return proc::Fail(c.message());
    if (domain_opt->count() == 0) domain = static_cast<int>(c.value().dist().domain_id());
    if (tag_opt->count() == 0) tag = c.value().dist().run_tag();
    // A run of truav-launch --secure: join with its monitor identity.
    const std::filesystem::path secured =
        std::filesystem::absolute(std::filesystem::path(run_dir) / "security" / "monitor.xml");
    const std::string base = dds::BaseConfigUri();
    std::error_code ec;
    if (std::filesystem::is_regular_file(secured, ec) && !dds::HasSecurity(base)) {
      const std::string uri = base + ",file://" + secured.string();
      if (setenv("CYCLONEDDS_URI", uri.c_str(), 1) != 0) return proc::Fail("setenv failed");
    }
  }
  config::DistConfig none;
  StatusOr<proc::RunIdentity> run = proc::ResolveRun(none, domain, tag);
  if (!run.ok()) return proc::Fail(run.message());
  auto participant = proc::JoinRun(run.value(), proc::MakeUserData("monitor", run.value()));
  if (!participant.ok()) return proc::Fail(participant.message());
  auto p = participant.value();
  auto status = dds::ActorStatusSubscriber::Create(p);
  if (!status.ok()) return proc::Fail(status.message());
  auto metrics = dds::MetricsSubscriber::Create(p);
  if (!metrics.ok()) return proc::Fail(metrics.message());
  auto discovery = dds::ParticipantDiscovery::Create(p);
  if (!discovery.ok()) return proc::Fail(discovery.message());

  monitor::MonitorView view(run.value().domain_id, run.value().run_tag, actor_timeout_s);
  const bool tty = isatty(STDOUT_FILENO) != 0;
  const auto period = std::chrono::duration_cast<dds::Duration>(
      std::chrono::duration<double>(once ? 0.2 : refresh_s));
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(wait_s));
  std::vector<dds::ActorStatus> st;
  std::vector<dds::LearnerMetrics> mt;
  while (!stop.load()) {
    st.clear();
    mt.clear();
    // Waiting on the status topic paces the loop (actors publish every status_period_s).
    StatusOr<size_t> n = status.value()->Take(&st, 1024, period);
    if (!n.ok()) return proc::Fail(n.message());
    n = metrics.value()->Take(&mt, 1024, dds::Duration::zero());
    if (!n.ok()) return proc::Fail(n.message());
    const auto now = std::chrono::steady_clock::now();
    for (const dds::ActorStatus& a : st) view.OnStatus(a, now);
    for (const dds::LearnerMetrics& m : mt) view.OnMetrics(m, now);
    StatusOr<std::vector<dds::DiscoveredParticipant>> alive = discovery.value()->Alive();
    if (alive.ok()) view.OnParticipants(alive.value());
    if (once) {
      // Complete: the learner's metrics and a status of every actor participant seen.
      const int actors = view.participants_with_role("actor");
      const bool complete = view.has_metrics() && view.participants_with_role("learner") > 0 &&
                            actors > 0 && view.num_actor_status() >= static_cast<size_t>(actors);
      if (complete || now >= deadline) {
        std::printf("%s\n", view.Json(now).c_str());
        if (!view.has_metrics() && view.participants_with_role("learner") == 0 &&
            view.participants_with_role("actor") == 0) {
          // Nothing answered: a wrong domain or tag, or no run. Say so, for scripts too.
          return proc::Fail("no run found on domain " + std::to_string(domain) + " tag " + tag +
                            " within the wait");
        }
        return 0;
      }
      continue;
    }
    std::printf("%s%s", tty ? "\033[H\033[2J" : "\n", view.Table(now).c_str());
    std::fflush(stdout);
  }
  return 0;
}
