// The actor's loop (truav-actor): num_envs simulator instances stepped together with batched
// policy inference; per policy version up to max_policy_lag + 1 rollouts of `steps` steps on
// every instance (instances continue across rollouts and auto-reset inside them), one Segment
// per instance and rollout; then it waits for newer weights. A weights sample is adopted only
// when its version equals the one inside its policy payload and it is newer than every version
// of its learner session the actor has had (any version of a session never seen before: a
// resumed learner, whose versions start again from its checkpoint, or a learner announcing its
// weights again under a new session because this actor's segments went unused, docs/wire.md).
// So no single sample, forged or replayed, keeps the actor from the real learner: the learner's
// next version of its session, or its next session, wins. A repeat of the current sample grants
// another lag + 1 rollouts, at most once per repeat_grant_wait of waiting (a flood of replays
// buys nothing more); anything else (a replay, an older version) is refused and counted. Status
// is published every status_period. The transport reaches it through dds::Sink/Source, so it
// runs over DDS (main.cc) or InMemoryChannel (tests). Not thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/dds/messages.h"
#include "common/dds/transport.h"
#include "common/policy/policy.h"
#include "common/policy/rollout.h"
#include "common/random/rng.h"
#include "common/sim/batch_env.h"
#include "common/status.h"
#include "truav/config.pb.h"

namespace truav::actor {

struct ActorOptions {
  uint32_t actor_id = 0;
  int num_envs = 1;        // dist.envs_per_actor
  int steps = 1;           // learn.steps_per_rollout: segment length
  int max_policy_lag = 0;  // dist.max_policy_lag: rollouts per weights sample = lag + 1
  // While waiting for weights, a log line this often (dist.weights_wait_timeout_s).
  dds::Duration weights_log_period = std::chrono::seconds(5);
  // A repeat of the current weights grants more rollouts only once the actor has waited this
  // long since its grant ran out (half of dist.weights_wait_timeout_s: the learner repeats its
  // weights after a whole one without segments).
  dds::Duration repeat_grant_wait = std::chrono::milliseconds(2500);
  dds::Duration status_period = std::chrono::seconds(1);  // dist.status_period_s
  uint64_t env_seed = 0;                                  // initial states of the instances
  uint64_t action_seed = 0;                               // action sampling
  sim::HardStartOptions hard_starts;                      // learn.hard_start_*
  sim::StartCurriculum start_curriculum;                  // learn.start_curriculum_*
  // Names this process's segment streams: random and non-zero (main.cc draws it), so a
  // restarted actor, whose seqs start again from 0, never repeats a (actor, instance,
  // incarnation, seq) key.
  uint64_t incarnation = 1;
  std::string host;
  int32_t pid = 0;
  int return_window = 100;  // episodes in the status's return statistics
};

// The options of a run config for actor `actor_id` (seeds derived from learn.seed and the id).
ActorOptions OptionsFromConfig(const config::RunConfig& config, uint32_t actor_id);

// Whether a weights sample's policy bytes are usable by an actor: they decode into a policy of
// this build's sizes whose version is `version`. nullopt when usable, else why not. Thread-safe
// (main.cc installs it as the weights reader's payload check).
std::optional<std::string> CheckWeightsPayload(std::string_view policy, uint64_t version);

// What the transport dropped before the actor saw it, for the status.
struct TransportRejects {
  uint64_t invalid = 0;      // failed the wire validation
  uint64_t undecodable = 0;  // refused by CheckWeightsPayload in the reader
};

struct ActorCounters {
  uint64_t rollouts = 0;
  uint64_t segments_sent = 0;
  uint64_t segments_failed = 0;  // Publish failed (e.g. learner gone): dropped
  uint64_t weights_received = 0;
  uint64_t weights_refused = 0;    // did not decode into a policy
  uint64_t weights_not_newer = 0;  // version not advancing, disagreeing with the payload, or of
                                   // a session seen before
  uint64_t env_steps = 0;
  uint64_t episodes = 0;
};

class Actor {
 public:
  // The sources, sinks and clock must outlive the actor. `rejected_messages` (optional) reports
  // the DDS layer's counts of weights samples it dropped, for the status.
  Actor(const sim::SimParams& params, const ActorOptions& options,
        dds::Source<dds::PolicyWeights>* weights, dds::Sink<dds::Segment>* segments,
        dds::Sink<dds::ActorStatus>* status, const dds::Clock* clock,
        std::function<TransportRejects()> rejected_messages = {});

  // Runs rollouts until *stop is set. Returns Ok then; an error only when taking weights fails.
  Status Run(const std::atomic<bool>& stop);

  // Waits until the lag bound allows a rollout (a policy is loaded and not used up), taking
  // every weights sample that has arrived meanwhile. Returns false when *stop was set first.
  StatusOr<bool> AwaitPolicy(const std::atomic<bool>& stop);
  // One rollout with the current policy (requires AwaitPolicy true), publishing its segments.
  void Rollout();
  // Publishes the status now.
  void PublishStatus();

  bool has_policy() const { return has_policy_; }
  uint64_t policy_version() const { return policy_.version(); }
  const ActorCounters& counters() const { return counters_; }

 private:
  // Takes what arrived (waiting at most timeout); loads the newest valid sample.
  Status TakeWeights(dds::Duration timeout);
  void MaybePublishStatus();

  ActorOptions options_;
  sim::BatchEnv env_;
  dds::Source<dds::PolicyWeights>* weights_;
  dds::Sink<dds::Segment>* segments_;
  dds::Sink<dds::ActorStatus>* status_;
  const dds::Clock* clock_;
  std::function<TransportRejects()> rejected_messages_;

  policy::Policy policy_;
  bool has_policy_ = false;
  uint64_t session_ = 0;   // learner_session of the current policy
  uint64_t checksum_ = 0;  // of the current policy's sample
  struct Session {
    uint64_t id = 0;
    uint64_t newest = 0;  // the newest version of it adopted
  };
  std::deque<Session> sessions_seen_;  // the most recent kMaxSessions, most recently adopted last
  int rollouts_left_ = 0;              // with the current weights
  // When the current grant ran out, and whether a repeat of the current sample came since.
  std::chrono::steady_clock::time_point used_up_at_{};
  bool repeat_pending_ = false;
  uint64_t next_seq_ = 0;
  ActorCounters counters_;

  policy::Rollout rollout_;
  std::vector<dds::Segment> out_;
  std::vector<dds::PolicyWeights> taken_;

  // Status: the most recent return_window episodes.
  std::deque<policy::EpisodeEnd> recent_;
  std::chrono::steady_clock::time_point last_status_{};
  uint64_t steps_at_last_status_ = 0;
  double steps_per_s_ = 0;
};

}  // namespace truav::actor
