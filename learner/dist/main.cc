// truav-learner: the learner process of a distributed run (see learner_process.h).
//   truav-learner --config C --run-dir D [--domain N] [--tag T] [--resume] [--log-level L]
// Exit 0 at a stop condition or on SIGINT/SIGTERM (after the final checkpoint), 1 on errors,
// CLI11's non-zero code for bad flags.
#include <filesystem>
#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/config/load.h"
#include "common/dds/dds.h"
#include "learner/dist/learner_process.h"
#include "learner/dist/process.h"

using namespace truav;

int main(int argc, char** argv) {
  CLI::App app{"truav-learner: PPO learner of a distributed truav run (segments in over DDS, "
               "weights and metrics out)"};
  std::string config_path, run_dir, log_level = "info";
  std::optional<int> domain;
  std::optional<std::string> tag;
  bool resume = false, record_segments = false;
  app.add_option("--config", config_path, "run config (.pbtxt) with learn and dist sections")
      ->required();
  app.add_option("--run-dir", run_dir, "run directory: checkpoint.bin, metrics.csv")->required();
  app.add_option("--domain", domain, "DDS domain id (overrides dist.domain_id)");
  app.add_option("--tag", tag, "run tag (overrides dist.run_tag)");
  app.add_flag("--resume", resume, "continue from <run-dir>/checkpoint.bin");
  app.add_flag("--record-segments", record_segments,
               "append the key of every segment used to <run-dir>/segments.csv (audit)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  CLI11_PARSE(app, argc, argv);

  if (run_dir.empty()) {
    return dist::Fail("--run-dir: must not be empty (it would write into the current directory)");
  }
  Status s = dist::SetLogLevel(log_level);
  if (!s.ok()) return dist::Fail(s.message());
  const std::atomic<bool>& stop = dist::InstallStopSignals();

  StatusOr<config::RunConfig> config = config::LoadRunConfig(config_path, {"learn", "dist"});
  if (!config.ok()) return dist::Fail(config.message());
  if (config.value().dist().stop_at_criterion().every_iterations() > 0 && !config.value().has_sim()) {
    return dist::Fail(config_path + ": dist.stop_at_criterion.every_iterations > 0 needs a sim "
                      "section (the task the policy is validated on)");
  }
  StatusOr<dist::RunIdentity> run = dist::ResolveRun(config.value().dist(), domain, tag);
  if (!run.ok()) return dist::Fail(run.message());
  std::error_code ec;
  std::filesystem::create_directories(run_dir, ec);
  if (ec) return dist::Fail(run_dir + ": cannot create run directory: " + ec.message());

  StatusOr<dist::RunDirLock> lock = dist::RunDirLock::Acquire(run_dir);
  if (!lock.ok()) return dist::Fail(lock.message());
  StatusOr<learner::Learner> learner = dist::OpenLearner(config.value(), run_dir, resume);
  if (!learner.ok()) return dist::Fail(learner.message());

  auto participant = dist::JoinRun(run.value(), dist::MakeUserData("learner", run.value()));
  if (!participant.ok()) return dist::Fail(participant.message());
  auto p = participant.value();
  // Discovery on loopback or a LAN takes well under a second.
  if (Status one = dist::RefuseSecondLearner(p, run.value(), std::chrono::milliseconds(1000));
      !one.ok())
    return dist::Fail(one.message());
  auto segments = dds::SegmentSubscriber::Create(p);
  if (!segments.ok()) return dist::Fail(segments.message());
  auto weights = dds::WeightsPublisher::Create(p);
  if (!weights.ok()) return dist::Fail(weights.message());
  auto metrics = dds::MetricsPublisher::Create(p);
  if (!metrics.ok()) return dist::Fail(metrics.message());
  auto status = dds::ActorStatusSubscriber::Create(p);
  if (!status.ok()) return dist::Fail(status.message());

  dist::LearnerIo io;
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
  dist::LearnerProcessOptions options = dist::OptionsFromConfig(config.value(), run_dir);
  options.record_segments = record_segments;
  spdlog::info("truav-learner: domain {} tag {} run dir {}{}", run.value().domain_id,
               run.value().run_tag, run_dir, resume ? " (resumed)" : "");

  s = dist::RunLearner(learner.value(), options, io, stop);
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
  if (!s.ok()) return dist::Fail(s.message());
  return 0;
}
