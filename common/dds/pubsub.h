// Typed DDS writers and readers for truav's four topics, with the same QoS on both sides:
//
// clang-format off
//   topic                        reliability durability      history
//   truav/<tag>/weights          reliable    transient-local writer keep-last 1,
//                                                            reader keep-last kWeightsReaderDepth
//   truav/<tag>/segments         reliable    volatile        writer keep-last N (max_samples),
//                                                            reader keep-all up to max_samples
//   truav/<tag>/actor_status     reliable    transient-local keep-last 1 per key (actor_id);
//                                                            reader: history_depth per key
//   truav/<tag>/learner_metrics  reliable    transient-local keep-last 1 per key (run_tag);
//                                                            reader: history_depth per key
// clang-format on
//
// Weights: a late-joining actor receives the current policy at once. Segments: nothing is lost
// while the learner keeps up; a writer never blocks on a reader that does not read (a stalled
// third-party reader cannot stall the run): a reader whose cache (SubscriberOptions::max_samples)
// stays full loses what the writer's last PublisherOptions::max_samples no longer hold, so memory
// stays bounded on both sides. (A reader in the writer's own process is served synchronously by
// Cyclone and can hold a write back for up to max_blocking.) Segments and weights are validated by
// a topic filter before they enter the reader's cache, so a flood of invalid samples pushes nothing
// out; a weights reader may also refuse samples whose policy bytes it cannot use
// (SubscriberOptions::weights_payload_check) there, and keeps the last kWeightsReaderDepth, so
// that neither a flood of unusable samples nor a short burst of usable ones pushes the real
// sample out before it is taken. Status/metrics: a monitor started at any time sees the latest
// sample of every actor and the learner's latest metrics.
//
// Subscriber::Take waits on a DDS waitset (never sleep-polls), skips samples without valid data,
// validates every sample (wire.h) and drops, counts and logs bad ones. Publisher::Publish
// validates before writing, so a local bug is reported to the caller instead of being dropped
// silently at the reader.
//
// Thread safety: Publish may be called from several threads; Take from one thread at a time;
// Interrupt, stats and counters from any thread.
#pragma once

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/dds/messages.h"
#include "common/dds/participant.h"
#include "common/dds/transport.h"
#include "common/dds/wire.h"

namespace truav::dds {

struct PublisherOptions {
  // A reliable write blocks at most this long when the writer cannot take it, then fails
  // (Publisher::stats().timeouts counts these). The keep-last writers of all four topics do not
  // wait for slow readers.
  Duration max_blocking = std::chrono::seconds(1);
  // Segments only: the writer keeps the last this many samples for retransmission.
  int32_t max_samples = 256;
  // Stamps timestamp_ns when a message leaves it 0. nullptr = SystemClock.
  const Clock* clock = nullptr;
};

// Weights samples a reader keeps until they are taken (the writer keeps only its latest).
inline constexpr int32_t kWeightsReaderDepth = 16;

// Checks a weights sample's policy bytes (version = PolicyWeights.version): nullopt when usable,
// else why not. Called on Cyclone's receive thread for every sample that passes the wire
// validation; it must be thread-safe and must not block.
using WeightsPayloadCheck =
    std::function<std::optional<std::string>(std::string_view policy, uint64_t version)>;

struct SubscriberOptions {
  // Segments only: at most this many received samples buffered in the reader (~29 KB each for
  // T = 200) before writers are held back.
  int32_t max_samples = 1024;
  // Status/metrics only: samples kept per key until taken (1 = the latest only). Weights readers
  // keep kWeightsReaderDepth.
  int32_t history_depth = 1;
  // Weights only: a sample this refuses is dropped before it enters the cache and counted as
  // RejectReason::kPayload. Empty = no check.
  WeightsPayloadCheck weights_payload_check;
};

struct PublisherStats {
  uint64_t published = 0;
  uint64_t invalid = 0;   // refused by local validation
  uint64_t timeouts = 0;  // write blocked past max_blocking
  uint64_t errors = 0;    // other DDS errors
  int64_t busy_ns = 0;    // time spent in Publish (convert, validate, serialise, send)
};

struct SubscriberStats {
  uint64_t received = 0;                               // valid samples returned by Take
  std::array<uint64_t, kNumRejectReasons> rejected{};  // by RejectReason
  uint64_t rejected_total = 0;
  int64_t busy_ns = 0;  // time spent taking, validating and converting (not waiting)
};

template <class Msg>
class Publisher final : public Sink<Msg> {
 public:
  static StatusOr<std::unique_ptr<Publisher>> Create(std::shared_ptr<Participant> participant,
                                                     const PublisherOptions& options = {});
  ~Publisher() override;

  Status Publish(const Msg& msg) override;
  // Subscribers currently matched (e.g. is a learner listening?).
  uint32_t matched_subscribers() const;
  // Waits (on a waitset, at most timeout) until at least n subscribers are matched.
  Status WaitForSubscribers(uint32_t n, Duration timeout);
  // Waits until every matched reliable reader has acknowledged everything written (e.g. before
  // an actor exits, so its last segments are not lost with the process).
  Status WaitForAcknowledgements(Duration timeout);
  PublisherStats stats() const;
  const std::string& topic_name() const { return topic_name_; }
  dds_entity_t writer_handle() const { return writer_; }

 private:
  Publisher() = default;
  std::shared_ptr<Participant> participant_;
  const Clock* clock_ = nullptr;
  std::string topic_name_;
  dds_entity_t topic_ = 0, writer_ = 0, match_ws_ = 0;
  std::atomic<uint64_t> published_{0}, invalid_{0}, timeouts_{0}, errors_{0};
  std::atomic<int64_t> busy_ns_{0};
};

template <class Msg>
class Subscriber final : public Source<Msg> {
 public:
  static StatusOr<std::unique_ptr<Subscriber>> Create(std::shared_ptr<Participant> participant,
                                                      const SubscriberOptions& options = {});
  ~Subscriber() override;

  StatusOr<size_t> Take(std::vector<Msg>* out, size_t max, Duration timeout) override;
  void Interrupt() override;
  // Publishers currently matched (e.g. how many actors have a segment writer).
  uint32_t matched_publishers() const;
  // Waits (on a waitset, at most timeout) until at least n publishers are matched.
  Status WaitForPublishers(uint32_t n, Duration timeout);
  uint64_t rejected(RejectReason reason) const {
    return rejected_[static_cast<int>(reason)].load(std::memory_order_relaxed);
  }
  uint64_t rejected_total() const;
  uint64_t received() const { return received_.load(std::memory_order_relaxed); }
  SubscriberStats stats() const;
  const std::string& topic_name() const { return topic_name_; }
  dds_entity_t reader_handle() const { return reader_; }

 private:
  Subscriber() = default;
  // Takes what is available without waiting; *taken counts all samples taken (valid or not).
  StatusOr<size_t> TakeAvailable(std::vector<Msg>* out, size_t max, size_t* taken);
  void CountRejection(const Rejection& r);
  // The topic filter (called on Cyclone's receive thread): validates, counts rejections.
  static bool Filter(const void* sample, void* arg);

  std::shared_ptr<Participant> participant_;
  // The run tag the filter validates against, published to Cyclone's receive thread with
  // release/acquire: the filter is handed over inside Cyclone, whose own synchronisation this
  // code does not rely on.
  std::atomic<const std::string*> filter_run_tag_{nullptr};
  WeightsPayloadCheck payload_check_;  // set before the filter is installed, then read-only
  std::string topic_name_;
  dds_entity_t topic_ = 0, reader_ = 0, readcond_ = 0, guard_ = 0, ws_ = 0, match_ws_ = 0;
  std::atomic<uint64_t> received_{0};
  std::array<std::atomic<uint64_t>, kNumRejectReasons> rejected_{};
  std::atomic<int64_t> busy_ns_{0};
};

using SegmentPublisher = Publisher<Segment>;
using SegmentSubscriber = Subscriber<Segment>;
using WeightsPublisher = Publisher<PolicyWeights>;
using WeightsSubscriber = Subscriber<PolicyWeights>;
using ActorStatusPublisher = Publisher<ActorStatus>;
using ActorStatusSubscriber = Subscriber<ActorStatus>;
using MetricsPublisher = Publisher<LearnerMetrics>;
using MetricsSubscriber = Subscriber<LearnerMetrics>;

// The QoS a truav writer (writer = true) or reader of the topic uses (caller deletes it with
// dds_delete_qos). Exposed for tools that create raw DDS entities (tests, foreign writers).
dds_qos_t* MakeQos(TopicKind kind, bool writer, const PublisherOptions& pub,
                   const SubscriberOptions& sub);

}  // namespace truav::dds
