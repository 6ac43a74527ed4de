// Where the learner gets experience from: an in-process set of environments (EnvSource) or, in
// the distributed setting, actors over DDS (ActorsSource). The training loop (train.h) sees only
// this interface: it collects, updates, publishes the new policy and reports the iteration
// through it, whatever the source.
#pragma once

#include <cstdint>
#include <vector>

#include "common/dds/messages.h"
#include "common/policy/policy.h"
#include "common/status.h"
#include "learner/segment.h"

namespace truav::learner {

// Which segment a batch row came from (segments.csv): its stream and place in it.
struct SegmentKey {
  uint32_t actor_id = 0, env_instance = 0;
  uint64_t seq = 0, policy_version = 0, incarnation = 0;
};

class ExperienceSource {
 public:
  virtual ~ExperienceSource() = default;
  // Fills *out with the next batch of segments, gathered by `policy` or (for a source whose
  // actors lag) a recent version of it, each segment recording the version that acted. `policy`
  // need only live for the call. Returns an error when no experience can be produced (e.g. the
  // transport failed, or a stop was requested: then stopped() is true); *out is then
  // unspecified.
  virtual Status Collect(const policy::Policy& policy, SegmentBatch* out) = 0;

  // Whether the last Collect returned because a stop was requested (not a failure).
  virtual bool stopped() const { return false; }

  // Makes `policy` the one the next batches are gathered with, where that takes more than
  // Collect's argument: actors elsewhere receive it (over DDS, as weights). Called before the
  // first Collect and after every update. An error when it cannot be announced.
  virtual Status Publish(const policy::Policy& /*policy*/) { return Status::Ok(); }

  // Adds what the source counts to an iteration's metrics (segments used and dropped, actors
  // alive), then, once the iteration is recorded, Report shows them to whoever watches the run
  // (over DDS, the metrics topic). Both do nothing for a source with nothing to add or show.
  virtual void AddCounters(dds::LearnerMetrics* /*m*/) {}
  virtual void Report(const dds::LearnerMetrics& /*m*/) {}

  // The segments of the last batch, row by row, for segments.csv; empty when they have no keys.
  virtual std::vector<SegmentKey> LastBatchKeys() const { return {}; }

  // Time spent inside the transport so far (ns); 0 without one.
  virtual int64_t TransportBusyNs() const { return 0; }

  // Logs what the source did over the run (segments received, used, dropped). Called once, at
  // the end of the loop.
  virtual void LogSummary() const {}
};

}  // namespace truav::learner
