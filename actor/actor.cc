#include "actor/actor.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "common/policy/policy_file.h"
#include "common/sim/params.h"

namespace truav::actor {
namespace {

// How long one wait for weights lasts at most, so that *stop is noticed promptly.
constexpr auto kStopCheckPeriod = std::chrono::milliseconds(200);

dds::Duration FromSeconds(double s) {
  return std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(s));
}

}  // namespace

ActorOptions OptionsFromConfig(const config::RunConfig& config, uint32_t actor_id) {
  ActorOptions o;
  o.actor_id = actor_id;
  o.num_envs = config.dist().envs_per_actor();
  o.steps = config.learn().steps_per_rollout();
  o.max_policy_lag = config.dist().max_policy_lag();
  o.weights_log_period = FromSeconds(config.dist().weights_wait_timeout_s());
  o.repeat_grant_wait = FromSeconds(config.dist().weights_wait_timeout_s() / 2);
  o.status_period = FromSeconds(config.dist().status_period_s());
  o.env_seed = random::DeriveSeed(config.learn().seed(), actor_id, 1);
  o.action_seed = random::DeriveSeed(config.learn().seed(), actor_id, 2);
  o.hard_starts = sim::MakeHardStarts(config.learn());
  o.start_curriculum = sim::MakeStartCurriculum(config.learn());
  return o;
}

std::optional<std::string> CheckWeightsPayload(std::string_view policy, uint64_t version) {
  StatusOr<policy::Policy> p = policy::DecodePolicy(std::string(policy), "the policy bytes");
  if (!p.ok()) return p.message();
  if (p.value().version() != version)
    return "its policy payload says version " + std::to_string(p.value().version());
  return std::nullopt;
}

Actor::Actor(const sim::SimParams& params, const ActorOptions& options,
             dds::Source<dds::PolicyWeights>* weights, dds::Sink<dds::Segment>* segments,
             dds::Sink<dds::ActorStatus>* status, const dds::Clock* clock,
             std::function<TransportRejects()> rejected_messages)
    : options_(options),
      env_(params, sim::BatchEnv::Options{options.num_envs, options.env_seed, true,
                                          sim::InitialMode::kRandom}),
      weights_(weights),
      segments_(segments),
      status_(status),
      clock_(clock),
      rejected_messages_(std::move(rejected_messages)),
      rollout_(options.num_envs, options.action_seed),
      out_(options.num_envs) {
  env_.SetHardStarts(options.hard_starts);
  last_status_ = clock_->Now();
}

Status Actor::TakeWeights(dds::Duration timeout) {
  taken_.clear();
  StatusOr<size_t> n = weights_->Take(&taken_, 16, timeout);
  if (!n.ok()) return n.status().WithPrefix("taking weights");
  // Newest first: the first one that is adopted wins.
  constexpr size_t kMaxSessions = 1024;
  for (auto it = taken_.rbegin(); it != taken_.rend(); ++it) {
    ++counters_.weights_received;
    const dds::PolicyWeights& w = *it;
    const bool same_session = has_policy_ && w.learner_session == session_;
    if (same_session && w.version == policy_.version() && w.checksum == checksum_) {
      repeat_pending_ = true;  // the learner asks again for this version (granted in AwaitPolicy)
      break;
    }
    auto refuse = [&](const std::string& why) {
      ++counters_.weights_not_newer;
      if (counters_.weights_not_newer <= 5 || counters_.weights_not_newer % 1000 == 0)
        spdlog::warn("actor {}: refused weights version {}: {} ({} so far)", options_.actor_id,
                     w.version, why, counters_.weights_not_newer);
    };
    auto seen = std::find_if(sessions_seen_.begin(), sessions_seen_.end(),
                             [&](const Session& s) { return s.id == w.learner_session; });
    if (seen != sessions_seen_.end() && w.version <= seen->newest) {
      refuse(fmt::format("not newer than version {} of its learner session{}", seen->newest,
                         same_session ? "" : " (an earlier one)"));
      continue;
    }
    StatusOr<policy::Policy> p =
        policy::DecodePolicy(w.policy, "weights version " + std::to_string(w.version));
    if (!p.ok()) {
      ++counters_.weights_refused;
      spdlog::error("actor {}: refused weights: {}", options_.actor_id, p.message());
      continue;
    }
    if (p.value().version() != w.version) {
      refuse("its policy payload says version " + std::to_string(p.value().version()));
      continue;
    }
    // The first policy and another learner session (a resumed learner, or the learner announcing
    // its weights again) are worth a line.
    const bool notable = !same_session;
    spdlog::log(notable ? spdlog::level::info : spdlog::level::debug,
                "actor {}: policy version {}{}{}", options_.actor_id, p.value().version(),
                has_policy_ ? " (was " + std::to_string(policy_.version()) + ")" : "",
                has_policy_ && !same_session ? ", another learner session" : "");
    if (seen != sessions_seen_.end()) sessions_seen_.erase(seen);
    sessions_seen_.push_back({w.learner_session, w.version});
    if (sessions_seen_.size() > kMaxSessions) sessions_seen_.pop_front();
    policy_ = std::move(p).value();
    has_policy_ = true;
    session_ = w.learner_session;
    checksum_ = w.checksum;
    rollouts_left_ = options_.max_policy_lag + 1;
    repeat_pending_ = false;
    break;
  }
  return Status::Ok();
}

StatusOr<bool> Actor::AwaitPolicy(const std::atomic<bool>& stop) {
  // Newer weights may have arrived during the last rollout.
  RETURN_IF_ERROR(TakeWeights(dds::Duration::zero()));
  const auto start = clock_->Now();
  auto next_log = start + options_.weights_log_period;
  auto grant_repeat = [&] {
    // A repeat of the current sample, once the grant has been used up for a while.
    if (!repeat_pending_ || !has_policy_ || rollouts_left_ > 0 ||
        clock_->Now() - used_up_at_ < options_.repeat_grant_wait)
      return;
    repeat_pending_ = false;
    rollouts_left_ = options_.max_policy_lag + 1;
  };
  grant_repeat();
  while (!has_policy_ || rollouts_left_ <= 0) {
    if (stop.load()) return false;
    MaybePublishStatus();
    RETURN_IF_ERROR(TakeWeights(std::min<dds::Duration>(kStopCheckPeriod, options_.status_period)));
    grant_repeat();
    const auto now = clock_->Now();
    if (now >= next_log && (!has_policy_ || rollouts_left_ <= 0)) {
      const double waited = std::chrono::duration<double>(now - start).count();
      if (has_policy_) {
        spdlog::warn(
            "actor {}: waiting for weights newer than version {} for {:.0f} s (is the "
            "learner running?)",
            options_.actor_id, policy_.version(), waited);
      } else {
        spdlog::warn(
            "actor {}: no weights yet after {:.0f} s (is the learner running with the "
            "same domain and tag?)",
            options_.actor_id, waited);
      }
      next_log = now + options_.weights_log_period;
    }
  }
  return true;
}

void Actor::Rollout() {
  using sim::kActDim;
  using sim::kObsDim;
  const int n = env_.num_envs(), T = options_.steps;
  env_.SetInitialScale(options_.start_curriculum.Scale(policy_.version()));
  for (int s = 0; s < n; ++s) {
    dds::Segment& m = out_[s];
    m.actor_id = options_.actor_id;
    m.env_instance = static_cast<uint32_t>(s);
    m.policy_version = policy_.version();
    m.seq = next_seq_;
    m.incarnation = options_.incarnation;
    m.num_steps = static_cast<uint32_t>(T);
    m.obs.resize(static_cast<size_t>(T) * kObsDim);
    m.actions.resize(static_cast<size_t>(T) * kActDim);
    m.log_probs.resize(T);
    m.rewards.resize(T);
    m.step_flags.resize(T);
    m.final_obs.clear();
    m.episode_returns.clear();
    m.episode_lengths.clear();
    m.episode_success.clear();
    m.timestamp_ns = 0;
  }
  // Each step into its instance's segment; each ended episode into it and the status window.
  struct Sink {
    Actor& a;
    void Observed(int s, int t, const double* obs) {
      std::copy_n(obs, kObsDim, a.out_[s].obs.begin() + static_cast<size_t>(t) * kObsDim);
    }
    void Stepped(int s, int t, const policy::RolloutStep& step) {
      dds::Segment& m = a.out_[s];
      std::copy_n(step.action, kActDim, m.actions.begin() + static_cast<size_t>(t) * kActDim);
      m.log_probs[t] = step.log_prob;
      m.rewards[t] = step.reward;
      m.step_flags[t] = step.terminated  ? dds::kStepTerminated
                        : step.truncated ? dds::kStepTruncated
                                         : 0;
      if (step.final_obs != nullptr) {
        m.final_obs.insert(m.final_obs.end(), step.final_obs, step.final_obs + kObsDim);
      }
    }
    void EpisodeEnded(int s, const policy::EpisodeEnd& e) {
      dds::Segment& m = a.out_[s];
      m.episode_returns.push_back(e.total_reward);
      m.episode_lengths.push_back(static_cast<uint32_t>(e.length));
      m.episode_success.push_back(e.terminated ? 0 : 1);  // survived
      a.recent_.push_back(e);
      if (a.recent_.size() > static_cast<size_t>(a.options_.return_window)) a.recent_.pop_front();
      ++a.counters_.episodes;
    }
  } sink{*this};
  rollout_.Run(policy_, env_, T, sink);
  counters_.env_steps += static_cast<uint64_t>(n) * static_cast<uint64_t>(T);
  const double* last = env_.observations();
  for (int s = 0; s < n; ++s) {
    out_[s].next_obs.assign(last + static_cast<size_t>(s) * kObsDim,
                            last + static_cast<size_t>(s + 1) * kObsDim);
  }
  ++next_seq_;
  ++counters_.rollouts;
  if (--rollouts_left_ == 0) {
    used_up_at_ = clock_->Now();
    repeat_pending_ = false;  // a repeat that came during the rollout asked for this one
  }

  // A learner that went away makes writes block until they time out: after the first failure
  // the rest of this rollout is dropped instead of blocking once per segment.
  for (int s = 0; s < n; ++s) {
    Status st = segments_->Publish(out_[s]);
    if (st.ok()) {
      ++counters_.segments_sent;
      continue;
    }
    counters_.segments_failed += static_cast<uint64_t>(n - s);
    spdlog::warn("actor {}: dropped {} segments of policy version {}: {}", options_.actor_id, n - s,
                 policy_.version(), st.message());
    break;
  }
  MaybePublishStatus();
}

void Actor::MaybePublishStatus() {
  if (clock_->Now() - last_status_ >= options_.status_period) PublishStatus();
}

void Actor::PublishStatus() {
  const auto now = clock_->Now();
  const double dt = std::chrono::duration<double>(now - last_status_).count();
  if (dt > 0) steps_per_s_ = static_cast<double>(counters_.env_steps - steps_at_last_status_) / dt;
  last_status_ = now;
  steps_at_last_status_ = counters_.env_steps;

  dds::ActorStatus st;
  st.actor_id = options_.actor_id;
  st.host = options_.host;
  st.pid = options_.pid;
  st.num_envs = static_cast<uint32_t>(options_.num_envs);
  st.env_steps_per_s = steps_per_s_;
  st.env_steps = counters_.env_steps;
  st.episodes = counters_.episodes;
  st.segments_sent = counters_.segments_sent;
  st.policy_version = has_policy_ ? policy_.version() : 0;
  st.return_count = static_cast<uint32_t>(recent_.size());
  if (!recent_.empty()) {
    const policy::EpisodeStatistics e = policy::SummarizeEpisodes(recent_.begin(), recent_.end());
    st.return_mean = e.return_mean;
    st.return_std = e.return_std;
    st.return_min = e.return_min;
    st.return_max = e.return_max;
    st.episode_length_mean = e.length_mean;
    st.survival_rate = e.survival_rate;
  }
  const TransportRejects transport = rejected_messages_ ? rejected_messages_() : TransportRejects{};
  st.weights_invalid = transport.invalid;
  st.weights_undecodable = counters_.weights_refused + transport.undecodable;
  st.weights_not_newer = counters_.weights_not_newer;
  st.segments_failed = counters_.segments_failed;
  st.messages_rejected = st.weights_invalid + st.weights_undecodable + st.weights_not_newer;
  Status s = status_->Publish(st);
  if (!s.ok()) spdlog::debug("actor {}: status not published: {}", options_.actor_id, s.message());
}

Status Actor::Run(const std::atomic<bool>& stop) {
  while (!stop.load()) {
    ASSIGN_OR_RETURN(const bool ready, AwaitPolicy(stop));
    if (!ready) break;
    Rollout();
  }
  PublishStatus();
  return Status::Ok();
}

}  // namespace truav::actor
