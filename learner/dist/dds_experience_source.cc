#include "learner/dist/dds_experience_source.h"

#include <algorithm>

#include <spdlog/spdlog.h>

namespace truav::dist {
namespace {

// How long one Take waits at most, so that *stop is noticed promptly.
constexpr auto kStopCheckPeriod = std::chrono::milliseconds(200);

}  // namespace

DdsExperienceSource::DdsExperienceSource(dds::Source<dds::Segment>* segments,
                                         const GatherOptions& options, const dds::Clock* clock,
                                         const std::atomic<bool>* stop,
                                         std::function<void(const WaitReport&)> on_wait)
    : source_(segments), options_(options), clock_(clock), stop_(stop),
      on_wait_(std::move(on_wait)) {}

void DdsExperienceSource::Admit(dds::Segment&& msg, uint64_t v) {
  if (msg.num_steps != static_cast<uint32_t>(options_.steps)) {
    ++counters_.wrong_shape;
    spdlog::warn("dropped segment of actor {} instance {}: {} steps, this run uses {}",
                 msg.actor_id, msg.env_instance, msg.num_steps, options_.steps);
    return;
  }
  const uint64_t lag = static_cast<uint64_t>(options_.max_policy_lag);
  if (msg.policy_version > v) {
    ++counters_.ahead;
    spdlog::debug("dropped segment of actor {}: policy version {} is ahead of the learner's {}",
                  msg.actor_id, msg.policy_version, v);
    return;
  }
  if (msg.policy_version + lag < v) {
    ++counters_.stale;
    spdlog::debug("dropped segment of actor {}: policy version {} lags the learner's {} by more "
                  "than {}", msg.actor_id, msg.policy_version, v, lag);
    return;
  }
  const auto key = std::make_pair(msg.actor_id, msg.env_instance);
  auto it = last_seq_.find(key);
  if (it != last_seq_.end() && msg.seq <= it->second) {
    ++counters_.duplicate;
    spdlog::warn("dropped duplicate segment: actor {} instance {} seq {} (last used {})",
                 msg.actor_id, msg.env_instance, msg.seq, it->second);
    return;
  }
  last_seq_[key] = msg.seq;
  pending_.push_back(std::move(msg));
}

Status DdsExperienceSource::Collect(const learner::Policy& policy, learner::SegmentBatch* out) {
  const uint64_t v = policy.version();
  const int need = options_.num_segments;
  const uint64_t lag = static_cast<uint64_t>(options_.max_policy_lag);
  // Kept segments that have become stale under the new version.
  std::deque<dds::Segment> kept;
  for (dds::Segment& m : pending_) {
    if (m.policy_version + lag < v) {
      ++counters_.stale;
    } else {
      kept.push_back(std::move(m));
    }
  }
  pending_.swap(kept);

  const auto start = clock_->Now();
  auto next_report = start + options_.wait_report_period;
  uint64_t received_at_last_report = counters_.received;
  while (static_cast<int>(pending_.size()) < need) {
    if (stop_->load()) {
      stopped_ = true;
      return Status::Error("stopped while gathering segments");
    }
    taken_.clear();
    StatusOr<size_t> n = source_->Take(&taken_, 4096, kStopCheckPeriod);
    if (!n.ok()) return Status::Error("taking segments: " + n.message());
    const auto now = clock_->Now();
    for (dds::Segment& m : taken_) {
      ++counters_.received;
      last_heard_[m.actor_id] = now;
      Admit(std::move(m), v);
    }
    if (now >= next_report && static_cast<int>(pending_.size()) < need) {
      WaitReport r;
      r.have = static_cast<int>(pending_.size());
      r.need = need;
      r.waited_s = std::chrono::duration<double>(now - start).count();
      r.nothing_arrived = counters_.received == received_at_last_report;
      received_at_last_report = counters_.received;
      next_report = now + options_.wait_report_period;
      if (on_wait_) on_wait_(r);
    }
  }

  out->Resize(need, options_.steps);
  last_batch_.clear();
  for (int s = 0; s < need; ++s) {
    const dds::Segment& m = pending_.front();
    ExpandSegment(m, s, out);
    last_batch_.push_back({m.actor_id, m.env_instance, m.seq, m.policy_version});
    pending_.pop_front();
  }
  counters_.used += need;
  return out->Validate();
}

void ExpandSegment(const dds::Segment& msg, int s, learner::SegmentBatch* out) {
  using learner::kActDim;
  using learner::kObsDim;
  const int T = out->steps;
  const size_t row0 = static_cast<size_t>(s) * T;
  std::copy(msg.obs.begin(), msg.obs.end(), out->obs.begin() + row0 * kObsDim);
  std::copy(msg.actions.begin(), msg.actions.end(), out->actions.begin() + row0 * kActDim);
  std::copy(msg.log_probs.begin(), msg.log_probs.end(), out->log_prob.begin() + row0);
  std::copy(msg.rewards.begin(), msg.rewards.end(), out->reward.begin() + row0);
  std::fill_n(out->final_obs.begin() + row0 * kObsDim, static_cast<size_t>(T) * kObsDim, 0.0);
  size_t truncated = 0, ended = 0;
  for (int t = 0; t < T; ++t) {
    const size_t k = row0 + t;
    const uint8_t f = msg.step_flags[t];
    out->terminated[k] = f == dds::kStepTerminated;
    out->truncated[k] = f == dds::kStepTruncated;
    if (f == dds::kStepTruncated) {
      std::copy_n(msg.final_obs.begin() + truncated * kObsDim, kObsDim,
                  out->final_obs.begin() + k * kObsDim);
      ++truncated;
    }
    if (f != 0 && ended < msg.episode_returns.size()) {
      out->episodes.push_back({msg.episode_returns[ended],
                               static_cast<int>(msg.episode_lengths[ended]),
                               f == dds::kStepTerminated});
      ++ended;
    }
  }
  std::copy(msg.next_obs.begin(), msg.next_obs.end(),
            out->last_obs.begin() + static_cast<size_t>(s) * kObsDim);
  out->policy_version[s] = msg.policy_version;
}

}  // namespace truav::dist
