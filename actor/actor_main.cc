// truav-actor: one actor process of a distributed run (see actor.h).
//   truav-actor --config C --actor-id N [--domain D] [--tag T] [--log-level L]
// Exit 0 on SIGINT/SIGTERM, 1 on errors, CLI11's non-zero code for bad flags.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <optional>
#include <random>

#include "actor/actor.h"
#include "common/config/load.h"
#include "common/dds/dds.h"
#include "common/proc/process.h"
#include "common/sim/params.h"

using namespace truav;

int main(int argc, char** argv) {
  CLI::App app{
      "truav-actor: simulates, samples actions with the latest weights and streams "
      "trajectory segments to the learner over DDS"};
  std::string config_path, log_level = "info";
  uint32_t actor_id = 0;
  std::optional<int> domain;
  std::optional<std::string> tag;
  app.add_option("--config", config_path, "run config (.pbtxt) with sim, learn and dist sections")
      ->required();
  app.add_option("--actor-id", actor_id, "this actor's id (unique in the run)")->required();
  app.add_option("--domain", domain, "DDS domain id (overrides dist.domain_id)");
  app.add_option("--tag", tag, "run tag (overrides dist.run_tag)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  CLI11_PARSE(app, argc, argv);

  Status s = proc::SetLogLevel(log_level);
  if (!s.ok()) return proc::Fail(s.message());
  const std::atomic<bool>& stop = proc::InstallStopSignals();

  StatusOr<config::RunConfig> config = config::LoadRunConfig(config_path, {"sim", "learn", "dist"});
  if (!config.ok()) return proc::Fail(config.message());
  StatusOr<proc::RunIdentity> run = proc::ResolveRun(config.value().dist(), domain, tag);
  if (!run.ok()) return proc::Fail(run.message());

  auto participant = proc::JoinRun(
      run.value(), proc::MakeUserData("actor", run.value(), "id=" + std::to_string(actor_id)));
  if (!participant.ok()) return proc::Fail(participant.message());
  auto p = participant.value();
  // Weights whose policy this actor cannot use never enter the reader's cache, so a flood of
  // them cannot push the real sample out.
  dds::SubscriberOptions weights_options;
  weights_options.weights_payload_check = &actor::CheckWeightsPayload;
  auto weights = dds::WeightsSubscriber::Create(p, weights_options);
  if (!weights.ok()) return proc::Fail(weights.message());
  // The writer's history holds at least two versions' worth of this actor's segments, so a
  // burst is never overwritten before the learner has acknowledged it.
  dds::PublisherOptions segment_options;
  segment_options.max_samples = std::max<int32_t>(
      segment_options.max_samples,
      2 * config.value().dist().envs_per_actor() * (config.value().dist().max_policy_lag() + 1));
  auto segments = dds::SegmentPublisher::Create(p, segment_options);
  if (!segments.ok()) return proc::Fail(segments.message());
  auto status = dds::ActorStatusPublisher::Create(p);
  if (!status.ok()) return proc::Fail(status.message());

  actor::ActorOptions options = actor::OptionsFromConfig(config.value(), actor_id);
  options.host = proc::HostName();
  options.pid = static_cast<int32_t>(getpid());
  options.incarnation = 0;
  while (options.incarnation == 0)
    options.incarnation = (uint64_t{std::random_device{}()} << 32) | std::random_device{}();
  const dds::WeightsSubscriber* w = weights.value().get();
  actor::Actor a(sim::MakeTrainingParams(config.value()), options, weights.value().get(),
                 segments.value().get(), status.value().get(), &dds::SystemClock::Instance(), [w] {
                   const uint64_t payload = w->rejected(dds::RejectReason::kPayload);
                   return actor::TransportRejects{w->rejected_total() - payload, payload};
                 });
  spdlog::info("truav-actor {}: domain {} tag {}, {} instances x {} steps per segment", actor_id,
               run.value().domain_id, run.value().run_tag, options.num_envs, options.steps);

  s = a.Run(stop);
  const actor::ActorCounters& c = a.counters();
  spdlog::info("actor {}: {} rollouts, {} segments sent, {} dropped, {} env steps, {} episodes",
               actor_id, c.rollouts, c.segments_sent, c.segments_failed, c.env_steps, c.episodes);
  // Deliver what is still in flight before the participant goes.
  (void)segments.value()->WaitForAcknowledgements(std::chrono::seconds(1));
  if (!s.ok()) return proc::Fail(s.message());
  return 0;
}
