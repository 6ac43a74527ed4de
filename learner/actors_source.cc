#include "learner/actors_source.h"

#include <spdlog/spdlog.h>

#include <random>

#include "common/policy/policy_file.h"

namespace truav::learner {
namespace {

uint64_t NewSession() {
  uint64_t session = 0;
  while (session == 0) session = (uint64_t{std::random_device{}()} << 32) | std::random_device{}();
  return session;
}

}  // namespace

ActorsSource::ActorsSource(const LearnerIo& io, const GatherOptions& gather, double actor_timeout_s,
                           int64_t first_iteration, const std::atomic<bool>& stop)
    : io_(io),
      clock_(io.clock ? *io.clock : dds::SystemClock::Instance()),
      options_(gather),
      actor_timeout_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(actor_timeout_s))),
      gather_(io.segments, gather, &clock_, &stop, [this](const WaitReport& r) { OnWait(r); }),
      // Versions start again from the checkpoint after a --resume: a session of its own tells
      // actors that this is a new learner.
      session_(NewSession()) {
  latest_.iteration = latest_.policy_version = static_cast<uint64_t>(first_iteration);
  latest_.env_steps =
      static_cast<uint64_t>(first_iteration * int64_t{gather.num_segments} * gather.steps);
}

Status ActorsSource::Collect(const policy::Policy& policy, SegmentBatch* out) {
  RETURN_IF_ERROR(gather_.Collect(policy, out));
  stall_warned_.clear();
  AnnounceAgain(false);  // an actor may be off the policy while others fill the batches
  return Status::Ok();
}

Status ActorsSource::Publish(const policy::Policy& policy) {
  last_weights_ = policy::EncodePolicy(policy);
  last_version_ = policy.version();
  return PublishWeights();
}

Status ActorsSource::PublishWeights() {
  dds::PolicyWeights w;
  w.learner_session = session_;
  w.version = w.iteration = last_version_;
  w.policy = last_weights_;
  Status s = io_.weights->Publish(w);
  return s.ok() ? s : s.WithPrefix("publishing weights");
}

void ActorsSource::DrainStatus() {
  if (io_.status == nullptr) return;
  statuses_.clear();
  if (io_.status->Take(&statuses_, 1024, dds::Duration::zero()).ok()) {
    for (const dds::ActorStatus& s : statuses_) {
      auto& last = heard_[s.actor_id];
      last = std::max(last, clock_.Now());
    }
  }
}

uint32_t ActorsSource::ActorsAlive() const {
  const auto now = clock_.Now();
  uint32_t n = 0;
  for (const auto& [id, t] : heard_) n += (now - t) <= actor_timeout_ ? 1 : 0;
  return n;
}

void ActorsSource::AddCounters(dds::LearnerMetrics* m) {
  for (const auto& [id, t] : gather_.last_heard()) {
    auto& last = heard_[id];
    last = std::max(last, t);
  }
  DrainStatus();
  const GatherCounters& gc = gather_.counters();
  m->segments_used = gc.used;
  m->segments_invalid = io_.segments_invalid ? io_.segments_invalid() : 0;
  m->status_invalid = io_.status_invalid ? io_.status_invalid() : 0;
  m->segments_stale = gc.stale;
  m->segments_ahead = gc.ahead;
  m->segments_duplicate = gc.duplicate;
  m->segments_seq_jump = gc.seq_jump;
  m->segments_wrong_shape = gc.wrong_shape;
  m->segments_logprob_mismatch = gc.logprob_mismatch;
  m->segments_dropped = gc.dropped() + m->segments_invalid;
  m->actors_alive = ActorsAlive();
}

void ActorsSource::Report(const dds::LearnerMetrics& m) {
  latest_ = m;
  Status s = io_.metrics->Publish(m);
  if (!s.ok()) spdlog::warn("publishing metrics: {}", s.message());
}

// While a batch waits, the latest iteration's metrics go out again every few seconds with the
// counters current and the reason (a heartbeat), and the reason is logged as a warning once per
// stall (again only when its cause changes).
void ActorsSource::OnWait(const WaitReport& r) {
  const std::string reason =
      fmt::format("waiting for segments of policy version {}: {}", last_version_, r.reason);
  dds::LearnerMetrics beat = latest_;
  AddCounters(&beat);
  beat.wait_reason = reason;
  beat.wait_s = r.waited_s;
  beat.timestamp_ns = 0;
  Status ms = io_.metrics->Publish(beat);
  if (!ms.ok()) spdlog::warn("publishing metrics: {}", ms.message());
  if (!r.report) return;
  if (r.cause != stall_warned_) {
    spdlog::warn("{} (after {:.1f} s; actors alive {})", reason, r.waited_s, beat.actors_alive);
    stall_warned_ = r.cause;
  } else {
    spdlog::info("{} (after {:.1f} s; actors alive {})", reason, r.waited_s, beat.actors_alive);
  }
  AnnounceAgain(true);
  if (r.nothing_arrived) {
    // Nothing is flowing (segments lost, actors restarted): tell them again what to run.
    Status s = PublishWeights();
    if (!s.ok()) spdlog::warn("{}", s.message());
  }
}

void ActorsSource::AnnounceAgain(bool publish_now) {
  const auto off = gather_.OffPolicyActors(options_.wait_report_period);
  if (off.empty()) return;
  std::string who;
  for (const auto& [id, what] : off) who += (who.empty() ? "" : ", ") + what;
  session_ = NewSession();
  spdlog::warn("{}: announcing the weights again under a new learner session", who);
  gather_.ForgetOffPolicy();
  if (!publish_now) return;
  Status s = PublishWeights();
  if (!s.ok()) spdlog::warn("{}", s.message());
}

void ActorsSource::LogSummary() const {
  const GatherCounters& c = gather_.counters();
  spdlog::info(
      "segments: {} received, {} used; dropped {} invalid, {} stale, {} ahead, {} "
      "duplicate, {} seq jumps, {} wrong length, {} log-prob mismatches",
      c.received, c.used, io_.segments_invalid ? io_.segments_invalid() : 0, c.stale, c.ahead,
      c.duplicate, c.seq_jump, c.wrong_shape, c.logprob_mismatch);
}

}  // namespace truav::learner
