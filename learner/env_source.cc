#include "learner/env_source.h"

#include <algorithm>

namespace truav::learner {

EnvSource::EnvSource(const sim::SimParams& params, int num_envs, int steps, uint64_t env_seed,
                     uint64_t action_seed, const sim::HardStartOptions& hard_starts,
                     const sim::StartCurriculum& curriculum)
    : env_(params, sim::BatchEnv::Options{num_envs, env_seed, true, sim::InitialMode::kRandom}),
      steps_(steps),
      curriculum_(curriculum),
      rng_(action_seed),
      actions_(static_cast<size_t>(num_envs) * policy::kActDim),
      log_prob_(num_envs),
      episode_return_(num_envs, 0.0),
      episode_length_(num_envs, 0) {
  env_.SetHardStarts(hard_starts);
}

Status EnvSource::Collect(const policy::Policy& policy, SegmentBatch* out) {
  const int n = env_.num_envs(), T = steps_;
  acting_.CopyFrom(policy);
  env_.SetInitialScale(curriculum_.Scale(policy.version()));
  out->Resize(n, T);
  std::fill(out->final_obs.begin(), out->final_obs.end(), 0.0);
  std::fill(out->policy_version.begin(), out->policy_version.end(), policy.version());
  for (int t = 0; t < T; ++t) {
    // Step() overwrites the observations: keep the ones acted on first.
    const double* obs = env_.observations();
    for (int s = 0; s < n; ++s) {
      const size_t k = static_cast<size_t>(s) * T + t;
      std::copy_n(obs + static_cast<size_t>(s) * policy::kObsDim, policy::kObsDim,
                  out->obs.begin() + k * policy::kObsDim);
    }
    acting_.Act(obs, n, rng_, actions_.data(), log_prob_.data());
    env_.Step(actions_.data(), &result_);
    for (int s = 0; s < n; ++s) {
      const size_t k = static_cast<size_t>(s) * T + t;
      std::copy_n(actions_.begin() + static_cast<size_t>(s) * policy::kActDim, policy::kActDim,
                  out->actions.begin() + k * policy::kActDim);
      out->log_prob[k] = log_prob_[s];
      out->reward[k] = result_.reward[s];
      out->terminated[k] = result_.terminated[s];
      out->truncated[k] = result_.truncated[s];
      episode_return_[s] += result_.reward[s];
      ++episode_length_[s];
      if (result_.terminated[s] || result_.truncated[s]) {
        if (result_.truncated[s]) {
          std::copy_n(result_.final_obs.begin() + static_cast<size_t>(s) * policy::kObsDim,
                      policy::kObsDim, out->final_obs.begin() + k * policy::kObsDim);
        }
        out->episodes.push_back(
            {episode_return_[s], episode_length_[s], result_.terminated[s] != 0});
        episode_return_[s] = 0;
        episode_length_[s] = 0;
      }
    }
  }
  std::copy_n(env_.observations(), static_cast<size_t>(n) * policy::kObsDim, out->last_obs.begin());
  return Status::Ok();
}

}  // namespace truav::learner
