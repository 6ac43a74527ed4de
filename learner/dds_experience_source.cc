#include "learner/dds_experience_source.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace truav::learner {
namespace {

// How long one Take waits at most, so that *stop is noticed promptly.
constexpr auto kStopCheckPeriod = std::chrono::milliseconds(200);

}  // namespace

DdsExperienceSource::DdsExperienceSource(dds::Source<dds::Segment>* segments,
                                         const GatherOptions& options, const dds::Clock* clock,
                                         const std::atomic<bool>* stop,
                                         std::function<void(const WaitReport&)> on_wait)
    : source_(segments),
      options_(options),
      clock_(clock),
      stop_(stop),
      on_wait_(std::move(on_wait)) {}

bool DdsExperienceSource::SeqFits(const dds::Segment& msg) {
  auto it = streams_.find(std::make_tuple(msg.actor_id, msg.env_instance, msg.incarnation));
  if (it == streams_.end()) return true;
  const Stream& st = it->second;
  if (msg.seq <= st.mark) {
    const uint64_t below = st.mark - msg.seq;
    if (below < kSeqWindow && !st.used[below]) return true;
    const uint64_t n = ++counters_.duplicate;
    if (n <= 5 || n % 1000 == 0)
      spdlog::warn("dropped duplicate segment: actor {} instance {} seq {} ({}; {} so far)",
                   msg.actor_id, msg.env_instance, msg.seq,
                   below < kSeqWindow
                       ? "used already"
                       : fmt::format("{} or more below the stream's last {}", kSeqWindow, st.mark),
                   n);
    return false;
  }
  if (msg.seq - st.mark > dds::kMaxSeqStep) {
    const uint64_t n = ++counters_.seq_jump;
    if (n <= 5 || n % 1000 == 0)
      spdlog::warn(
          "dropped segment of actor {} instance {}: seq {} jumps {} past the stream's "
          "last {} (at most {} allowed; {} so far)",
          msg.actor_id, msg.env_instance, msg.seq, msg.seq - st.mark, st.mark, dds::kMaxSeqStep, n);
    return false;
  }
  return true;
}

void DdsExperienceSource::MarkUsed(const dds::Segment& msg) {
  const StreamKey key = std::make_tuple(msg.actor_id, msg.env_instance, msg.incarnation);
  auto it = streams_.find(key);
  if (it == streams_.end()) {
    // Bounds the memory of a peer that invents streams; no test makes the 65,537 streams it takes.
    if (streams_.size() >= kMaxStreams) {
      auto oldest = streams_.begin();
      for (auto j = streams_.begin(); j != streams_.end(); ++j) {
        if (j->second.last_admitted < oldest->second.last_admitted) oldest = j;
      }
      streams_.erase(oldest);
    }
    Stream& st = streams_[key];
    st.mark = msg.seq;
    st.used.set(0);
    st.last_admitted = admitted_;
    return;
  }
  Stream& st = it->second;
  if (msg.seq > st.mark) {
    const uint64_t step = msg.seq - st.mark;
    if (step >= kSeqWindow) {
      st.used.reset();
    } else {
      st.used <<= step;
    }
    st.mark = msg.seq;
    st.used.set(0);
  } else {
    st.used.set(st.mark - msg.seq);
  }
  st.last_admitted = admitted_;
}

void DdsExperienceSource::PolicyDrop(uint32_t actor, const char* reason) {
  ActorTrack& t = tracks_[actor];
  if (t.policy_drops++ == 0) t.first_drop = clock_->Now();
  t.reason = reason;
}

std::vector<std::pair<uint32_t, std::string>> DdsExperienceSource::OffPolicyActors(
    dds::Duration period) const {
  std::vector<std::pair<uint32_t, std::string>> out;
  const auto now = clock_->Now();
  for (const auto& [actor, t] : tracks_) {
    if (t.policy_drops == 0 || now - t.first_drop < period) continue;
    out.emplace_back(actor, fmt::format("actor {} ({} segments dropped, the last for {})", actor,
                                        t.policy_drops, t.reason));
  }
  return out;
}

void DdsExperienceSource::ForgetOffPolicy() { tracks_.clear(); }

void DdsExperienceSource::ExplainWait(const GatherCounters& since, double waited_s,
                                      WaitReport* r) const {
  const GatherCounters& c = counters_;
  const uint64_t dropped = c.dropped() - since.dropped();
  if (dropped == 0) {
    if (c.received == since.received) {
      r->reason =
          fmt::format("no segment received for {:.0f} s; have {}/{}", waited_s, r->have, r->need);
      r->cause = "nothing received";
    } else {
      r->reason = fmt::format("{} segments received, none dropped; have {}/{}",
                              c.received - since.received, r->have, r->need);
      r->cause = "too few received";
    }
    return;
  }
  std::string counts, names;
  auto add = [&](uint64_t now, uint64_t before, const char* name) {
    if (now == before) return;
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", name, now - before);
    names += fmt::format("{}{}", names.empty() ? "" : ", ", name);
  };
  add(c.logprob_mismatch, since.logprob_mismatch, "log-prob mismatch");
  add(c.ahead, since.ahead, "ahead");
  add(c.stale, since.stale, "stale");
  add(c.duplicate, since.duplicate, "duplicate");
  add(c.seq_jump, since.seq_jump, "seq jump");
  add(c.wrong_shape, since.wrong_shape, "wrong length");
  r->reason = fmt::format("{} segments dropped ({}), the last from actor {}; have {}/{}", dropped,
                          counts, last_dropped_actor_, r->have, r->need);
  r->cause = "dropped: " + names;
}

bool DdsExperienceSource::LogProbsAgree(const dds::Segment& msg) {
  policy::Policy* policy = nullptr;
  for (policy::Policy& p : recent_) {
    if (p.version() == msg.policy_version) policy = &p;
  }
  if (policy == nullptr) {
    ++counters_.stale;
    PolicyDrop(msg.actor_id, "a policy version this learner never published");
    spdlog::debug(
        "dropped segment of actor {}: policy version {} is not one this learner "
        "published",
        msg.actor_id, msg.policy_version);
    return false;
  }
  using policy::kActDim;
  using policy::kObsDim;
  const int T = static_cast<int>(msg.num_steps);
  const int n = std::min(T, kCheckedSteps);
  check_obs_.resize(static_cast<size_t>(n) * policy::kObsDim);
  check_act_.resize(static_cast<size_t>(n) * policy::kActDim);
  check_lp_.resize(n);
  std::vector<int>& steps = check_steps_;
  steps.resize(n);
  const double stride = static_cast<double>(T) / n;
  const double offset = std::uniform_real_distribution<double>(0, stride)(pick_);
  for (int i = 0; i < n; ++i) {
    const int t = std::min(T - 1, static_cast<int>(offset + i * stride));
    steps[i] = t;
    std::copy_n(msg.obs.begin() + static_cast<size_t>(t) * policy::kObsDim, policy::kObsDim,
                check_obs_.begin() + static_cast<size_t>(i) * policy::kObsDim);
    std::copy_n(msg.actions.begin() + static_cast<size_t>(t) * policy::kActDim, policy::kActDim,
                check_act_.begin() + static_cast<size_t>(i) * policy::kActDim);
  }
  policy->LogProb(check_obs_.data(), n, check_act_.data(), check_lp_.data());
  for (int i = 0; i < n; ++i) {
    const double claimed = msg.log_probs[steps[i]];
    if (!(std::abs(check_lp_[i] - claimed) <= kLogProbTolerance)) {
      const uint64_t k = ++counters_.logprob_mismatch;
      PolicyDrop(msg.actor_id, "log-prob mismatch");
      if (k <= 5 || k % 1000 == 0)
        spdlog::warn(
            "dropped segment of actor {} instance {} seq {}: its log_probs disagree with "
            "policy version {} (step {}: {:.6g}, the policy gives {:.6g}; {} so far)",
            msg.actor_id, msg.env_instance, msg.seq, msg.policy_version, steps[i], claimed,
            check_lp_[i], k);
      return false;
    }
  }
  return true;
}

void DdsExperienceSource::Admit(dds::Segment&& msg, uint64_t v) {
  ++admitted_;
  if (msg.num_steps != static_cast<uint32_t>(options_.steps)) {
    const uint64_t n = ++counters_.wrong_shape;
    if (n <= 5 || n % 1000 == 0)
      spdlog::warn(
          "dropped segment of actor {} instance {}: {} steps, this run uses {} ({} so "
          "far)",
          msg.actor_id, msg.env_instance, msg.num_steps, options_.steps, n);
    return;
  }
  if (!SeqFits(msg)) return;
  const uint64_t lag = static_cast<uint64_t>(options_.max_policy_lag);
  if (msg.policy_version > v) {
    ++counters_.ahead;
    PolicyDrop(msg.actor_id, "a policy version ahead of the learner's");
    spdlog::debug("dropped segment of actor {}: policy version {} is ahead of the learner's {}",
                  msg.actor_id, msg.policy_version, v);
    return;
  }
  if (msg.policy_version + lag < v) {
    ++counters_.stale;
    PolicyDrop(msg.actor_id, "a stale policy version");
    spdlog::debug(
        "dropped segment of actor {}: policy version {} lags the learner's {} by more "
        "than {}",
        msg.actor_id, msg.policy_version, v, lag);
    return;
  }
  if (!LogProbsAgree(msg)) return;
  MarkUsed(msg);
  tracks_.erase(msg.actor_id);
  pending_.push_back(std::move(msg));
}

Status DdsExperienceSource::Collect(const policy::Policy& policy, learner::SegmentBatch* out) {
  const uint64_t v = policy.version();
  const int need = options_.num_segments;
  const uint64_t lag = static_cast<uint64_t>(options_.max_policy_lag);
  // The policies segments may come from: the last lag + 1 versions this learner published.
  if (!recent_.empty() && recent_.back().version() > v) recent_.clear();
  if (recent_.empty() || recent_.back().version() != v) recent_.push_back(policy);
  while (!recent_.empty() && recent_.front().version() + lag < v) recent_.pop_front();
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
  auto next_heartbeat = start + std::min(options_.heartbeat_period, options_.wait_report_period);
  uint64_t received_at_last_report = counters_.received;
  const GatherCounters at_start = counters_;
  while (static_cast<int>(pending_.size()) < need) {
    if (stop_->load()) {
      stopped_ = true;
      return Status::Unavailable("stopped while gathering segments");
    }
    taken_.clear();
    StatusOr<size_t> n = source_->Take(&taken_, 4096, kStopCheckPeriod);
    if (!n.ok()) return n.status().WithPrefix("taking segments");
    const auto now = clock_->Now();
    for (dds::Segment& m : taken_) {
      ++counters_.received;
      last_heard_[m.actor_id] = now;
      const uint32_t actor = m.actor_id;
      const uint64_t dropped = counters_.dropped();
      Admit(std::move(m), v);
      if (counters_.dropped() != dropped) last_dropped_actor_ = actor;
    }
    const int have = static_cast<int>(pending_.size());
    if (have >= need || (now < next_report && now < next_heartbeat)) continue;
    WaitReport r;
    r.have = have;
    r.need = need;
    r.waited_s = std::chrono::duration<double>(now - start).count();
    ExplainWait(at_start, r.waited_s, &r);
    if (now >= next_report) {
      r.report = true;
      r.nothing_arrived = counters_.received == received_at_last_report;
      received_at_last_report = counters_.received;
      next_report = now + options_.wait_report_period;
    }
    next_heartbeat = now + options_.heartbeat_period;
    if (on_wait_) on_wait_(r);
  }

  out->Resize(need, options_.steps);
  last_batch_.clear();
  for (int s = 0; s < need; ++s) {
    const dds::Segment& m = pending_.front();
    ExpandSegment(m, s, out);
    last_batch_.push_back({m.actor_id, m.env_instance, m.seq, m.policy_version, m.incarnation});
    pending_.pop_front();
  }
  counters_.used += need;
  return out->Validate();
}

void ExpandSegment(const dds::Segment& msg, int s, learner::SegmentBatch* out) {
  using policy::kActDim;
  using policy::kObsDim;
  const int T = out->steps;
  const size_t row0 = static_cast<size_t>(s) * T;
  std::copy(msg.obs.begin(), msg.obs.end(), out->obs.begin() + row0 * policy::kObsDim);
  std::copy(msg.actions.begin(), msg.actions.end(), out->actions.begin() + row0 * policy::kActDim);
  std::copy(msg.log_probs.begin(), msg.log_probs.end(), out->log_prob.begin() + row0);
  std::copy(msg.rewards.begin(), msg.rewards.end(), out->reward.begin() + row0);
  std::fill_n(out->final_obs.begin() + row0 * policy::kObsDim,
              static_cast<size_t>(T) * policy::kObsDim, 0.0);
  size_t truncated = 0, ended = 0;
  for (int t = 0; t < T; ++t) {
    const size_t k = row0 + t;
    const uint8_t f = msg.step_flags[t];
    out->terminated[k] = f == dds::kStepTerminated;
    out->truncated[k] = f == dds::kStepTruncated;
    if (f == dds::kStepTruncated) {
      std::copy_n(msg.final_obs.begin() + truncated * policy::kObsDim, policy::kObsDim,
                  out->final_obs.begin() + k * policy::kObsDim);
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
            out->last_obs.begin() + static_cast<size_t>(s) * policy::kObsDim);
  out->policy_version[s] = msg.policy_version;
}

}  // namespace truav::learner
