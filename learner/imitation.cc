#include "learner/imitation.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "common/control/pid_controller.h"
#include "common/random/rng.h"
#include "common/sim/batch_env.h"

namespace truav::learner {

Demonstrations FlyPid(const sim::SimParams& params, int episodes, uint64_t seed, double gamma,
                      double action_noise, policy::Policy* pilot) {
  Demonstrations d;
  if (episodes <= 0) return d;
  sim::BatchEnv::Options o;
  o.num_envs = episodes;
  o.seed = seed;
  o.auto_reset = false;  // instance i flies episode i, then stops
  sim::BatchEnv env(params, o);
  control::PidController pid(params, control::PidGains{}, episodes);
  for (int i = 0; i < episodes; ++i) pid.Reset(i);
  // Per instance, its rows in order (obs, action, reward), gathered into d afterwards.
  struct Track {
    std::vector<double> obs, actions, rewards;
  };
  std::vector<Track> tracks(episodes);
  std::vector<double> actions(static_cast<size_t>(episodes) * sim::kActDim);
  std::vector<double> executed(actions.size()), noise(actions.size());
  random::Rng rng(random::DeriveSeed(seed, 0xA11CE, 1));
  std::vector<uint8_t> was_active(episodes);
  sim::StepResult result;
  for (int alive = episodes; alive > 0;) {
    pid.Act(env, actions.data());
    const double* obs = env.observations();
    for (int i = 0; i < episodes; ++i) {
      was_active[i] = env.active(i);
      if (!was_active[i]) continue;
      Track& t = tracks[i];
      t.obs.insert(t.obs.end(), obs + static_cast<size_t>(i) * sim::kObsDim,
                   obs + static_cast<size_t>(i + 1) * sim::kObsDim);
      t.actions.insert(t.actions.end(), actions.begin() + static_cast<size_t>(i) * sim::kActDim,
                       actions.begin() + static_cast<size_t>(i + 1) * sim::kActDim);
    }
    if (pilot != nullptr) {
      pilot->Mean(obs, episodes, executed.data());
    } else {
      executed = actions;
    }
    if (action_noise > 0) {
      rng.FillNormal(noise.data(), static_cast<int>(noise.size()));
      for (size_t k = 0; k < actions.size(); ++k) {
        executed[k] = std::clamp(executed[k] + action_noise * noise[k], -1.0, 1.0);
      }
    }
    env.Step(executed.data(), &result);
    for (int i = 0; i < episodes; ++i) {
      if (!was_active[i]) continue;
      tracks[i].rewards.push_back(result.reward[i]);
      if (result.terminated[i] || result.truncated[i]) {
        --alive;
        ++d.episodes;
        d.survived += result.terminated[i] ? 0 : 1;
      }
    }
  }
  for (const Track& t : tracks) {
    const size_t n = t.rewards.size();
    d.obs.insert(d.obs.end(), t.obs.begin(), t.obs.end());
    d.actions.insert(d.actions.end(), t.actions.begin(), t.actions.end());
    std::vector<double> ret(n);
    double g = 0;
    for (size_t k = n; k-- > 0;) ret[k] = g = t.rewards[k] + gamma * g;
    d.returns.insert(d.returns.end(), ret.begin(), ret.end());
    d.lengths.push_back(static_cast<int>(n));
  }
  return d;
}

StatusOr<ImitationStats> WarmStartByImitation(const config::RunConfig& run, Learner* learner) {
  const config::LearnConfig& l = run.learn();
  if (learner->iteration() != 0) {
    return Status::InvalidArgument(
        "learn.imitation_episodes: the warm start by imitation starts a new run; this learner is "
        "at iteration {}",
        learner->iteration());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const sim::SimParams params = sim::MakeTrainingParams(run);
  Demonstrations all;
  StatusOr<ImitationStats> s = Status::Internal("no imitation round");
  for (int round = 0; round < l.imitation_rounds(); ++round) {
    policy::Policy pilot = learner->policy();
    const Demonstrations d =
        FlyPid(params, l.imitation_episodes(), random::DeriveSeed(l.seed(), 0xD3A0, 3 + round),
               l.gamma(), l.imitation_action_noise(), round == 0 ? nullptr : &pilot);
    spdlog::info(
        "warm start by imitation, round {}: {} flew {} episodes ({} rows, {:.0f}% alive "
        "at the end)",
        round + 1, round == 0 ? "the PID" : "the policy", d.episodes, d.rows(),
        d.episodes ? 100.0 * d.survived / d.episodes : 0.0);
    all.obs.insert(all.obs.end(), d.obs.begin(), d.obs.end());
    all.actions.insert(all.actions.end(), d.actions.begin(), d.actions.end());
    all.returns.insert(all.returns.end(), d.returns.begin(), d.returns.end());
    all.lengths.insert(all.lengths.end(), d.lengths.begin(), d.lengths.end());
    s = learner->Imitate(all, d.rows(), l.imitation_epochs(), l.imitation_minibatch_rows(),
                         l.imitation_learning_rate());
    if (!s.ok()) return s.status().WithPrefix("warm start by imitation");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  learner->set_training_time_s(learner->training_time_s() + seconds);
  const ImitationStats& st = s.value();
  spdlog::info(
      "warm start by imitation: {} rows fitted, {} gradient steps in the last round: action MSE "
      "{:.4f} -> {:.4f}, value loss {:.3f} -> {:.3f} ({:.1f} s in all)",
      st.rows, st.gradient_steps, st.action_mse_before, st.action_mse_after, st.value_loss_before,
      st.value_loss_after, seconds);
  return s;
}

}  // namespace truav::learner
