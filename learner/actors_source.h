// The learner's ExperienceSource when actors run elsewhere, over DDS (or, in tests, in-memory
// channels): segments in through a DdsExperienceSource, the policy out as weights, the
// iteration's metrics out on the metrics topic, and while a batch waits a heartbeat there with
// the reason. Actors alive are those heard from (status or segments) within actor_timeout_s.
// Actors whose segments go unused for their policy follow weights this learner does not have:
// the current weights go out again under a new learner session, which every actor adopts
// (docs/wire.md). Not thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/dds/messages.h"
#include "common/dds/transport.h"
#include "learner/dds_experience_source.h"
#include "learner/experience_source.h"

namespace truav::learner {

// The transport of a learner process.
struct LearnerIo {
  dds::Source<dds::Segment>* segments = nullptr;
  dds::Sink<dds::PolicyWeights>* weights = nullptr;
  dds::Sink<dds::LearnerMetrics>* metrics = nullptr;
  dds::Source<dds::ActorStatus>* status = nullptr;  // optional: actors alive also from segments
  // Total time spent inside the transport so far (ns), e.g. the sum of the DDS entities'
  // stats().busy_ns; empty = 0 (no DDS).
  std::function<int64_t()> transport_busy_ns;
  // Samples the transport's validation dropped so far (Subscriber::rejected_total); empty = 0.
  std::function<uint64_t()> segments_invalid, status_invalid;
  const dds::Clock* clock = nullptr;  // nullptr = SystemClock
};

class ActorsSource final : public ExperienceSource {
 public:
  // `io`'s endpoints and `stop` must outlive this object; io.segments, io.weights and
  // io.metrics are required. `first_iteration`: the learner's iteration (the heartbeats'
  // iteration until the first update).
  ActorsSource(const LearnerIo& io, const GatherOptions& gather, double actor_timeout_s,
               int64_t first_iteration, const std::atomic<bool>& stop);

  Status Collect(const policy::Policy& policy, SegmentBatch* out) override;
  bool stopped() const override { return gather_.stopped(); }
  // The weights of `policy`, version = its version, under this learner's session.
  Status Publish(const policy::Policy& policy) override;
  // Segment counters, rejects of the transport and actors alive.
  void AddCounters(dds::LearnerMetrics* m) override;
  // Publishes m on the metrics topic (a failure is logged) and keeps it for the heartbeats.
  void Report(const dds::LearnerMetrics& m) override;
  std::vector<SegmentKey> LastBatchKeys() const override { return gather_.LastBatchKeys(); }
  int64_t TransportBusyNs() const override {
    return io_.transport_busy_ns ? io_.transport_busy_ns() : 0;
  }
  void LogSummary() const override;

 private:
  // The last published policy's weights under the current session.
  Status PublishWeights();
  void OnWait(const WaitReport& r);
  // Takes the actors' status samples that have arrived (they count as heard from).
  void DrainStatus();
  uint32_t ActorsAlive() const;
  // Announces the current weights again under a new session when some actor is off the
  // policy; now, or with the next weights (publish_now false).
  void AnnounceAgain(bool publish_now);

  LearnerIo io_;
  const dds::Clock& clock_;
  GatherOptions options_;
  std::chrono::steady_clock::duration actor_timeout_;
  DdsExperienceSource gather_;
  uint64_t session_;
  std::string last_weights_;  // the policy bytes of the last Publish
  uint64_t last_version_ = 0;
  dds::LearnerMetrics latest_;  // the last iteration's, for heartbeats
  std::string stall_warned_;    // the cause of this stall already warned about
  std::map<uint32_t, std::chrono::steady_clock::time_point> heard_;  // per actor
  std::vector<dds::ActorStatus> statuses_;
};

}  // namespace truav::learner
