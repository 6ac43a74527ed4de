#include "learner/env_source.h"

#include <algorithm>

namespace truav::learner {

EnvSource::EnvSource(const sim::SimParams& params, int num_envs, int steps, uint64_t env_seed,
                     uint64_t action_seed, const sim::HardStartOptions& hard_starts,
                     const sim::StartCurriculum& curriculum)
    : env_(params, sim::BatchEnv::Options{num_envs, env_seed, true, sim::InitialMode::kRandom}),
      steps_(steps),
      curriculum_(curriculum),
      rollout_(num_envs, action_seed) {
  env_.SetHardStarts(hard_starts);
}

Status EnvSource::Collect(const policy::Policy& policy, SegmentBatch* out) {
  const int n = env_.num_envs(), T = steps_;
  acting_.CopyFrom(policy);
  env_.SetInitialScale(curriculum_.Scale(policy.version()));
  out->Resize(n, T);
  std::fill(out->final_obs.begin(), out->final_obs.end(), 0.0);
  std::fill(out->policy_version.begin(), out->policy_version.end(), policy.version());
  // Step t of environment s is row s * T + t of the batch.
  struct Sink {
    SegmentBatch& b;
    int T;
    size_t Row(int s, int t) const { return static_cast<size_t>(s) * T + t; }
    void Observed(int s, int t, const double* obs) {
      std::copy_n(obs, policy::kObsDim, b.obs.begin() + Row(s, t) * policy::kObsDim);
    }
    void Stepped(int s, int t, const policy::RolloutStep& step) {
      const size_t k = Row(s, t);
      std::copy_n(step.action, policy::kActDim, b.actions.begin() + k * policy::kActDim);
      b.log_prob[k] = step.log_prob;
      b.reward[k] = step.reward;
      b.terminated[k] = step.terminated;
      b.truncated[k] = step.truncated;
      if (step.final_obs != nullptr) {
        std::copy_n(step.final_obs, policy::kObsDim, b.final_obs.begin() + k * policy::kObsDim);
      }
    }
    void EpisodeEnded(int, const policy::EpisodeEnd& e) { b.episodes.push_back(e); }
  } sink{*out, T};
  rollout_.Run(acting_, env_, T, sink);
  std::copy_n(env_.observations(), static_cast<size_t>(n) * policy::kObsDim, out->last_obs.begin());
  return Status::Ok();
}

}  // namespace truav::learner
