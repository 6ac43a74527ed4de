// The rollout: a policy acting on a batch of environments for a number of steps, with the
// episodes that end on the way; the one loop that the actor (segments for the learner over DDS)
// and the in-process source (learner::EnvSource) both run, each writing the steps in its own
// layout through a sink. And the statistics of a set of ended episodes, computed once for the
// learner's metrics and the actor's status.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/policy/policy.h"
#include "common/random/rng.h"
#include "common/sim/batch_env.h"

namespace truav::policy {

// An episode that ended during a rollout.
struct EpisodeEnd {
  double total_reward = 0;  // undiscounted sum of Eq. 11 rewards
  int length = 0;           // steps
  bool terminated = false;  // crashed (true) or reached its step limit (false: it survived)
};

// Return, length and survival over a set of ended episodes (all 0 when there are none).
struct EpisodeStatistics {
  uint64_t count = 0;
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;  // population std
  double length_mean = 0;
  double survival_rate = 0;  // share that reached the step limit without a crash
};

// Over [first, last), iterators to EpisodeEnd.
template <class It>
EpisodeStatistics SummarizeEpisodes(It first, It last) {
  EpisodeStatistics st;
  if (first == last) return st;
  double sum = 0, sq = 0, len = 0, survived = 0;
  st.return_min = st.return_max = first->total_reward;
  for (It e = first; e != last; ++e, ++st.count) {
    sum += e->total_reward;
    sq += e->total_reward * e->total_reward;
    len += e->length;
    survived += e->terminated ? 0 : 1;
    st.return_min = std::min(st.return_min, e->total_reward);
    st.return_max = std::max(st.return_max, e->total_reward);
  }
  const double n = static_cast<double>(st.count);
  st.return_mean = sum / n;
  st.return_std = std::sqrt(std::max(0.0, sq / n - st.return_mean * st.return_mean));
  st.length_mean = len / n;
  st.survival_rate = survived / n;
  return st;
}

// What one environment did in one step of a rollout.
struct RolloutStep {
  const double* action;     // kActDim: the Gaussian sample as drawn (not clipped)
  double log_prob;          // its log-density under the acting policy
  double reward;            // Eq. 11
  bool terminated;          // the episode ended by a crash: no bootstrap
  bool truncated;           // the episode reached its step limit: bootstrap from final_obs
  const double* final_obs;  // kObsDim, the last observation, when truncated; else nullptr
};

// Runs rollouts of a policy on one sim::BatchEnv (which must auto-reset), keeping each
// environment's running episode return and length across rollouts. Not thread-safe.
class Rollout {
 public:
  // Actions are drawn with an RNG seeded with `action_seed`.
  Rollout(int num_envs, uint64_t action_seed)
      : rng_(action_seed),
        actions_(static_cast<size_t>(num_envs) * kActDim),
        log_prob_(num_envs),
        episode_return_(num_envs, 0.0),
        episode_length_(num_envs, 0) {}

  // `steps` steps of `policy` on `env` (num_envs as constructed). For each step t and environment
  // s, in this order: sink.Observed(s, t, obs) with the kObsDim observation acted on, then, after
  // the step, sink.Stepped(s, t, step) and, when the step ended an episode,
  // sink.EpisodeEnded(s, end). env.observations() afterwards holds the observations after the
  // last step.
  template <class Sink>
  void Run(Policy& policy, sim::BatchEnv& env, int steps, Sink& sink) {
    const int n = env.num_envs();
    for (int t = 0; t < steps; ++t) {
      // Step() overwrites the observations: hand over the ones acted on first.
      const double* obs = env.observations();
      for (int s = 0; s < n; ++s) sink.Observed(s, t, obs + static_cast<size_t>(s) * kObsDim);
      policy.Act(obs, n, rng_, actions_.data(), log_prob_.data());
      env.Step(actions_.data(), &result_);
      for (int s = 0; s < n; ++s) {
        const bool terminated = result_.terminated[s] != 0, truncated = result_.truncated[s] != 0;
        const RolloutStep step{
            actions_.data() + static_cast<size_t>(s) * kActDim,
            log_prob_[s],
            result_.reward[s],
            terminated,
            truncated,
            truncated ? result_.final_obs.data() + static_cast<size_t>(s) * kObsDim : nullptr};
        sink.Stepped(s, t, step);
        episode_return_[s] += result_.reward[s];
        ++episode_length_[s];
        if (terminated || truncated) {
          sink.EpisodeEnded(s, EpisodeEnd{episode_return_[s], episode_length_[s], terminated});
          episode_return_[s] = 0;
          episode_length_[s] = 0;
        }
      }
    }
  }

 private:
  random::Rng rng_;
  sim::StepResult result_;
  std::vector<double> actions_, log_prob_;
  std::vector<double> episode_return_;  // per environment, so far
  std::vector<int> episode_length_;
};

}  // namespace truav::policy
