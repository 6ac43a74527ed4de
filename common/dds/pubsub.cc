#include "common/dds/pubsub.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <type_traits>

namespace truav::dds {

namespace {

using SteadyClock = std::chrono::steady_clock;

int64_t ElapsedNs(SteadyClock::time_point since) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - since).count();
}

// now + timeout without overflow for "forever" (Duration::max()).
SteadyClock::time_point Deadline(Duration timeout) {
  return SteadyClock::now() + std::min<Duration>(timeout, std::chrono::hours(24 * 365));
}

dds_duration_t ToDds(Duration d) {
  return std::max<int64_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
}

// Keyless topics whose readers validate in a topic filter (Subscriber::Create), so Take need not.
template <class Msg>
constexpr bool kValidatedByFilter =
    std::is_same_v<Msg, Segment> || std::is_same_v<Msg, PolicyWeights>;

}  // namespace

dds_qos_t* MakeQos(TopicKind kind, bool writer, const PublisherOptions& pub,
                   const SubscriberOptions& sub) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, ToDds(pub.max_blocking));
  switch (kind) {
    case TopicKind::kWeights:
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      // The reader keeps a few, so that a burst of other samples arriving after the real one
      // does not push it out before the actor takes it.
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, writer ? 1 : kWeightsReaderDepth);
      break;
    case TopicKind::kSegments: {
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      // The writer keeps the last max_samples (Cyclone never blocks a keep-last writer on a
      // reader that does not acknowledge), so a reader that stops reading cannot stall the
      // actors; the reader keeps all it has received, up to max_samples.
      const int32_t n = std::max<int32_t>(1, writer ? pub.max_samples : sub.max_samples);
      if (writer) {
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, n);
      } else {
        dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
        dds_qset_resource_limits(q, n, DDS_LENGTH_UNLIMITED, n);
      }
      break;
    }
    case TopicKind::kActorStatus:
    case TopicKind::kLearnerMetrics:
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST,
                       writer ? 1 : std::max<int32_t>(1, sub.history_depth));
      break;
  }
  return q;
}

// ---------------------------------------------------------------------------------------------
// Publisher

template <class Msg>
StatusOr<std::unique_ptr<Publisher<Msg>>> Publisher<Msg>::Create(
    std::shared_ptr<Participant> participant, const PublisherOptions& options) {
  if (!participant) return Status::Unavailable("Publisher::Create: no participant");
  std::unique_ptr<Publisher> p(new Publisher());
  p->participant_ = participant;
  p->clock_ = options.clock ? options.clock : &SystemClock::Instance();
  p->topic_name_ = participant->topic_name(Wire<Msg>::kKind);
  p->topic_ = dds_create_topic(participant->handle(), Wire<Msg>::Descriptor(),
                               p->topic_name_.c_str(), nullptr, nullptr);
  if (p->topic_ < 0) return DdsError("creating DDS topic " + p->topic_name_, p->topic_);
  dds_qos_t* qos = MakeQos(Wire<Msg>::kKind, true, options, SubscriberOptions{});
  p->writer_ = dds_create_writer(participant->handle(), p->topic_, qos, nullptr);
  dds_delete_qos(qos);
  if (p->writer_ < 0) return DdsError("creating DDS writer on " + p->topic_name_, p->writer_);
  dds_return_t rc = dds_set_status_mask(p->writer_, DDS_PUBLICATION_MATCHED_STATUS);
  if (rc < 0) return DdsError("setting status mask on " + p->topic_name_, rc);
  p->match_ws_ = dds_create_waitset(participant->handle());
  if (p->match_ws_ < 0) return DdsError("creating DDS waitset", p->match_ws_);
  rc = dds_waitset_attach(p->match_ws_, p->writer_, 0);
  if (rc < 0) return DdsError("attaching writer to waitset", rc);
  return p;
}

template <class Msg>
Publisher<Msg>::~Publisher() {
  // Deleting the writer first unregisters its instances (readers see them disposed).
  if (match_ws_ > 0) dds_delete(match_ws_);
  if (writer_ > 0) dds_delete(writer_);
  if (topic_ > 0) dds_delete(topic_);
}

template <class Msg>
Status Publisher<Msg>::Publish(const Msg& msg) {
  const auto t0 = SteadyClock::now();
  typename Wire<Msg>::C c;
  const std::string& tag = participant_->run_tag();
  Wire<Msg>::ToWire(msg, tag, clock_->UnixNanos(), &c);
  if (auto rej = Wire<Msg>::Validate(c, tag)) {
    invalid_.fetch_add(1, std::memory_order_relaxed);
    busy_ns_.fetch_add(ElapsedNs(t0), std::memory_order_relaxed);
    return Status::InvalidArgument("not publishing invalid message on {}: {}: {}", topic_name_,
                                   RejectReasonName(rej->reason), rej->detail);
  }
  const dds_return_t rc = dds_write(writer_, &c);
  busy_ns_.fetch_add(ElapsedNs(t0), std::memory_order_relaxed);
  if (rc < 0) {
    if (rc == DDS_RETCODE_TIMEOUT)
      timeouts_.fetch_add(1, std::memory_order_relaxed);
    else
      errors_.fetch_add(1, std::memory_order_relaxed);
    return DdsError("writing on " + topic_name_ +
                        (rc == DDS_RETCODE_TIMEOUT ? " (readers not keeping up)" : ""),
                    rc);
  }
  published_.fetch_add(1, std::memory_order_relaxed);
  return Status::Ok();
}

template <class Msg>
uint32_t Publisher<Msg>::matched_subscribers() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
  return st.current_count;
}

template <class Msg>
Status Publisher<Msg>::WaitForSubscribers(uint32_t n, Duration timeout) {
  const auto deadline = Deadline(timeout);
  for (;;) {
    if (matched_subscribers() >= n) return Status::Ok();
    const auto left = deadline - SteadyClock::now();
    if (left <= Duration::zero())
      return Status::Unavailable("timed out waiting for {} subscriber(s) on {} ({} matched)", n,
                                 topic_name_, matched_subscribers());
    const dds_return_t rc = dds_waitset_wait(match_ws_, nullptr, 0, ToDds(left));
    if (rc < 0) return DdsError("waiting on " + topic_name_, rc);
  }
}

template <class Msg>
Status Publisher<Msg>::WaitForAcknowledgements(Duration timeout) {
  const dds_return_t rc = dds_wait_for_acks(writer_, ToDds(timeout));
  if (rc < 0) return DdsError("waiting for acknowledgements on " + topic_name_, rc);
  return Status::Ok();
}

template <class Msg>
PublisherStats Publisher<Msg>::stats() const {
  PublisherStats s;
  s.published = published_.load(std::memory_order_relaxed);
  s.invalid = invalid_.load(std::memory_order_relaxed);
  s.timeouts = timeouts_.load(std::memory_order_relaxed);
  s.errors = errors_.load(std::memory_order_relaxed);
  s.busy_ns = busy_ns_.load(std::memory_order_relaxed);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Subscriber

template <class Msg>
StatusOr<std::unique_ptr<Subscriber<Msg>>> Subscriber<Msg>::Create(
    std::shared_ptr<Participant> participant, const SubscriberOptions& options) {
  if (!participant) return Status::Unavailable("Subscriber::Create: no participant");
  std::unique_ptr<Subscriber> s(new Subscriber());
  s->participant_ = participant;
  s->topic_name_ = participant->topic_name(Wire<Msg>::kKind);
  const dds_entity_t pp = participant->handle();
  s->topic_ =
      dds_create_topic(pp, Wire<Msg>::Descriptor(), s->topic_name_.c_str(), nullptr, nullptr);
  if (s->topic_ < 0) return DdsError("creating DDS topic " + s->topic_name_, s->topic_);
  if constexpr (kValidatedByFilter<Msg>) {
    // Validation as a topic filter: an invalid sample never enters the reader's cache, so a
    // flood of bad samples cannot push out a good one (weights keep only the latest sample) or
    // fill the cache and hold back the real writers (segments). These topics are keyless; the
    // filter sees only samples with data.
    dds_topic_filter filter{};
    filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    filter.f.sample_arg = &Subscriber::Filter;
    filter.arg = s.get();
    if constexpr (std::is_same_v<Msg, PolicyWeights>) {
      s->payload_check_ = options.weights_payload_check;
    }
    s->filter_run_tag_.store(&s->participant_->run_tag(), std::memory_order_release);
    const dds_return_t frc = dds_set_topic_filter_extended(s->topic_, &filter);
    if (frc < 0) return DdsError("setting the validation filter on " + s->topic_name_, frc);
  }
  dds_qos_t* qos = MakeQos(Wire<Msg>::kKind, false, PublisherOptions{}, options);
  s->reader_ = dds_create_reader(pp, s->topic_, qos, nullptr);
  dds_delete_qos(qos);
  if (s->reader_ < 0) return DdsError("creating DDS reader on " + s->topic_name_, s->reader_);
  s->readcond_ = dds_create_readcondition(s->reader_, DDS_ANY_STATE);
  if (s->readcond_ < 0) return DdsError("creating DDS read condition", s->readcond_);
  s->guard_ = dds_create_guardcondition(pp);
  if (s->guard_ < 0) return DdsError("creating DDS guard condition", s->guard_);
  s->ws_ = dds_create_waitset(pp);
  if (s->ws_ < 0) return DdsError("creating DDS waitset", s->ws_);
  dds_return_t rc = dds_waitset_attach(s->ws_, s->readcond_, 0);
  if (rc >= 0) rc = dds_waitset_attach(s->ws_, s->guard_, 1);
  if (rc < 0) return DdsError("attaching to DDS waitset", rc);
  rc = dds_set_status_mask(s->reader_, DDS_SUBSCRIPTION_MATCHED_STATUS);
  if (rc < 0) return DdsError("setting status mask on " + s->topic_name_, rc);
  s->match_ws_ = dds_create_waitset(pp);
  if (s->match_ws_ < 0) return DdsError("creating DDS waitset", s->match_ws_);
  rc = dds_waitset_attach(s->match_ws_, s->reader_, 0);
  if (rc < 0) return DdsError("attaching reader to waitset", rc);
  return s;
}

template <class Msg>
Subscriber<Msg>::~Subscriber() {
  if (ws_ > 0) dds_delete(ws_);
  if (match_ws_ > 0) dds_delete(match_ws_);
  if (guard_ > 0) dds_delete(guard_);
  if (reader_ > 0) dds_delete(reader_);  // also deletes the read condition
  if (topic_ > 0) dds_delete(topic_);
}

template <class Msg>
bool Subscriber<Msg>::Filter(const void* sample, void* arg) {
  auto* self = static_cast<Subscriber*>(arg);
  const auto& c = *static_cast<const typename Wire<Msg>::C*>(sample);
  const std::string* run_tag = self->filter_run_tag_.load(std::memory_order_acquire);
  if (auto rej = Wire<Msg>::Validate(c, *run_tag)) {
    self->CountRejection(*rej);
    return false;
  }
  if constexpr (std::is_same_v<Msg, PolicyWeights>) {
    if (self->payload_check_) {
      const std::string_view bytes(reinterpret_cast<const char*>(c.policy._buffer),
                                   c.policy._length);
      if (std::optional<std::string> why = self->payload_check_(bytes, c.version)) {
        self->CountRejection({RejectReason::kPayload,
                              "version " + std::to_string(c.version) + ": " + std::move(*why)});
        return false;
      }
    }
  }
  return true;
}

template <class Msg>
void Subscriber<Msg>::CountRejection(const Rejection& r) {
  const uint64_t n = rejected_[static_cast<int>(r.reason)].fetch_add(1) + 1;
  // The first few of each reason, then one in a thousand: a flood of bad samples must not flood
  // the log.
  if (n <= 5 || n % 1000 == 0)
    spdlog::warn("dds: dropped sample on {}: {}: {} ({} so far for this reason)", topic_name_,
                 RejectReasonName(r.reason), r.detail, n);
}

template <class Msg>
StatusOr<size_t> Subscriber<Msg>::TakeAvailable(std::vector<Msg>* out, size_t max, size_t* taken) {
  constexpr size_t kBatch = 32;
  using C = typename Wire<Msg>::C;
  const std::string& tag = participant_->run_tag();
  size_t valid = 0;
  *taken = 0;
  while (valid < max) {
    void* buf[kBatch] = {nullptr};  // buf[0] == nullptr: Cyclone loans the samples
    dds_sample_info_t info[kBatch];
    const size_t want = std::min(kBatch, max - valid);
    const dds_return_t n = dds_take(reader_, buf, info, want, static_cast<uint32_t>(want));
    if (n < 0) return DdsError("taking from " + topic_name_, n);
    if (n == 0) break;
    *taken += static_cast<size_t>(n);
    for (int32_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;  // dispose/unregister notification
      const C& c = *static_cast<const C*>(buf[i]);
      if constexpr (!kValidatedByFilter<Msg>) {  // the topic filter already validated it
        if (auto rej = Wire<Msg>::Validate(c, tag)) {
          CountRejection(*rej);
          continue;
        }
      }
      out->emplace_back();
      Wire<Msg>::FromWire(c, &out->back());
      ++valid;
    }
    const dds_return_t rc = dds_return_loan(reader_, buf, n);
    if (rc < 0) return DdsError("returning loan to " + topic_name_, rc);
    if (static_cast<size_t>(n) < want) break;
  }
  received_.fetch_add(valid, std::memory_order_relaxed);
  return valid;
}

template <class Msg>
StatusOr<size_t> Subscriber<Msg>::Take(std::vector<Msg>* out, size_t max, Duration timeout) {
  if (max == 0) return size_t{0};
  const auto deadline = Deadline(timeout);
  for (;;) {
    const auto t0 = SteadyClock::now();
    size_t taken = 0;
    auto got = TakeAvailable(out, max, &taken);
    busy_ns_.fetch_add(ElapsedNs(t0), std::memory_order_relaxed);
    if (!got.ok() || got.value() > 0) return got;
    bool interrupted = false;
    dds_take_guardcondition(guard_, &interrupted);
    if (interrupted) return size_t{0};
    const auto left = deadline - SteadyClock::now();
    if (left <= Duration::zero()) return size_t{0};
    if (taken > 0) continue;  // only invalid samples: look again before waiting
    const dds_return_t rc = dds_waitset_wait(ws_, nullptr, 0, ToDds(left));
    if (rc < 0) return DdsError("waiting on " + topic_name_, rc);
  }
}

template <class Msg>
void Subscriber<Msg>::Interrupt() {
  dds_set_guardcondition(guard_, true);
}

template <class Msg>
uint32_t Subscriber<Msg>::matched_publishers() const {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader_, &st) < 0) return 0;
  return st.current_count;
}

template <class Msg>
Status Subscriber<Msg>::WaitForPublishers(uint32_t n, Duration timeout) {
  const auto deadline = Deadline(timeout);
  for (;;) {
    if (matched_publishers() >= n) return Status::Ok();
    const auto left = deadline - SteadyClock::now();
    if (left <= Duration::zero())
      return Status::Unavailable("timed out waiting for {} publisher(s) on {} ({} matched)", n,
                                 topic_name_, matched_publishers());
    const dds_return_t rc = dds_waitset_wait(match_ws_, nullptr, 0, ToDds(left));
    if (rc < 0) return DdsError("waiting on " + topic_name_, rc);
  }
}

template <class Msg>
uint64_t Subscriber<Msg>::rejected_total() const {
  uint64_t t = 0;
  for (const auto& r : rejected_) t += r.load(std::memory_order_relaxed);
  return t;
}

template <class Msg>
SubscriberStats Subscriber<Msg>::stats() const {
  SubscriberStats s;
  s.received = received();
  for (int i = 0; i < kNumRejectReasons; ++i) s.rejected[i] = rejected_[i].load();
  s.rejected_total = rejected_total();
  s.busy_ns = busy_ns_.load(std::memory_order_relaxed);
  return s;
}

template class Publisher<Segment>;
template class Publisher<PolicyWeights>;
template class Publisher<ActorStatus>;
template class Publisher<LearnerMetrics>;
template class Subscriber<Segment>;
template class Subscriber<PolicyWeights>;
template class Subscriber<ActorStatus>;
template class Subscriber<LearnerMetrics>;

}  // namespace truav::dds
