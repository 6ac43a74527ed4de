// truav-learner: the learner process of a distributed run (see learner_process.h).
//   truav-learner --config C --run-dir D [--domain N] [--tag T] [--resume | --init-from CKPT]
//                 [--log-level L]
//   truav-learner --check --config C --run-dir D [--resume | --init-from CKPT]
// Exit 0 at a stop condition or on SIGINT/SIGTERM (after the final checkpoint), 1 on errors,
// CLI11's non-zero code for bad flags.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>

#include "common/config/load.h"
#include "common/dds/dds.h"
#include "common/proc/process.h"
#include "learner/learner_process.h"

using namespace truav;

int main(int argc, char** argv) {
  CLI::App app{
      "truav-learner: PPO learner of a distributed truav run (segments in over DDS, "
      "weights and metrics out)"};
  std::string config_path, run_dir, init_from, log_level = "info";
  std::optional<int> domain;
  std::optional<std::string> tag;
  bool resume = false, record_segments = false, check = false;
  app.add_option("--config", config_path, "run config (.pbtxt) with learn and dist sections")
      ->required();
  app.add_option("--run-dir", run_dir, "run directory: checkpoint.bin, metrics.csv")->required();
  app.add_option("--domain", domain, "DDS domain id (overrides dist.domain_id)");
  app.add_option("--tag", tag, "run tag (overrides dist.run_tag)");
  app.add_flag("--resume", resume, "continue from <run-dir>/checkpoint.bin");
  app.add_option("--init-from", init_from,
                 "start a new run from this learner checkpoint's networks and normaliser (a warm "
                 "start; the iteration, Adam and the learning-rate schedule start afresh)");
  app.add_flag("--record-segments", record_segments,
               "append the key of every segment used to <run-dir>/segments.csv (audit)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  app.add_flag("--check", check,
               "only check that the run could start (the config and, with --resume, the "
               "checkpoint against it); writes nothing, exit 0 when it could");
  CLI11_PARSE(app, argc, argv);

  if (run_dir.empty()) {
    return proc::Fail("--run-dir: must not be empty (it would write into the current directory)");
  }
  Status s = proc::SetLogLevel(log_level);
  if (!s.ok()) return proc::Fail(s.message());
  const std::atomic<bool>& stop = proc::InstallStopSignals();

  StatusOr<config::RunConfig> config = config::LoadRunConfig(config_path, {"learn", "dist"});
  if (!config.ok()) return proc::Fail(config.message());
  if (config.value().dist().stop_at_criterion().every_iterations() > 0 &&
      !config.value().has_sim()) {
    return proc::Fail(config_path +
                      ": dist.stop_at_criterion.every_iterations > 0 needs a sim "
                      "section (the task the policy is validated on)");
  }
  if (check) {
    StatusOr<learner::Learner> learner =
        learner::OpenLearner(config.value(), run_dir, resume, init_from);
    if (!learner.ok()) return proc::Fail(learner.message());
    return 0;
  }
  StatusOr<proc::RunIdentity> run = proc::ResolveRun(config.value().dist(), domain, tag);
  if (!run.ok()) return proc::Fail(run.message());
  std::error_code ec;
  std::filesystem::create_directories(run_dir, ec);
  if (ec) return proc::Fail(run_dir + ": cannot create run directory: " + ec.message());

  StatusOr<learner::RunDirLock> lock = learner::RunDirLock::Acquire(run_dir);
  if (!lock.ok()) return proc::Fail(lock.message());
  StatusOr<learner::Learner> learner =
      learner::OpenLearner(config.value(), run_dir, resume, init_from);
  if (!learner.ok()) return proc::Fail(learner.message());
  // Before joining the run: the actors wait for the first weights, which are the warm start's.
  if (Status w = learner::WarmStartNewRun(config.value(), resume, init_from, &learner.value());
      !w.ok())
    return proc::Fail(w.message());

  auto participant = proc::JoinRun(run.value(), proc::MakeUserData("learner", run.value()));
  if (!participant.ok()) return proc::Fail(participant.message());
  auto p = participant.value();
  // Discovery on loopback or a LAN takes well under a second.
  if (Status one = proc::RefuseSecondLearner(p, run.value(), std::chrono::milliseconds(1000));
      !one.ok())
    return proc::Fail(one.message());
  auto segments = dds::SegmentSubscriber::Create(p);
  if (!segments.ok()) return proc::Fail(segments.message());
  auto weights = dds::WeightsPublisher::Create(p);
  if (!weights.ok()) return proc::Fail(weights.message());
  auto metrics = dds::MetricsPublisher::Create(p);
  if (!metrics.ok()) return proc::Fail(metrics.message());
  auto status = dds::ActorStatusSubscriber::Create(p);
  if (!status.ok()) return proc::Fail(status.message());

  learner::LearnerIo io;
  io.segments = segments.value().get();
  io.weights = weights.value().get();
  io.metrics = metrics.value().get();
  io.status = status.value().get();
  io.transport_busy_ns = [&] {
    return segments.value()->stats().busy_ns + weights.value()->stats().busy_ns +
           metrics.value()->stats().busy_ns + status.value()->stats().busy_ns;
  };
  io.segments_invalid = [&] { return segments.value()->rejected_total(); };
  io.status_invalid = [&] { return status.value()->rejected_total(); };
  learner::LearnerProcessOptions options = learner::OptionsFromConfig(config.value(), run_dir);
  options.train.record_segments = record_segments;
  spdlog::info("truav-learner: domain {} tag {} run dir {}{}", run.value().domain_id,
               run.value().run_tag, run_dir, resume ? " (resumed)" : "");

  s = learner::RunLearner(learner.value(), options, io, stop);
  const dds::SubscriberStats st = segments.value()->stats();
  std::string reasons;
  for (int r = 0; r < dds::kNumRejectReasons; ++r) {
    if (st.rejected[r] == 0) continue;
    reasons += std::string(reasons.empty() ? "" : ", ") +
               dds::RejectReasonName(static_cast<dds::RejectReason>(r)) + " " +
               std::to_string(st.rejected[r]);
  }
  spdlog::info("segment messages: {} valid, {} rejected by validation{}", st.received,
               st.rejected_total, reasons.empty() ? "" : " (" + reasons + ")");
  // Let a late monitor or actor see the last weights and metrics before the participant goes.
  (void)weights.value()->WaitForAcknowledgements(std::chrono::seconds(2));
  if (!s.ok()) return proc::Fail(s.message());
  return 0;
}
