#include "common/config/rules.h"

namespace truav::config {

RuleSet LearnRules() {
  RuleSet r;
#define G(expr)                       \
  [](const RunConfig& c) -> double {  \
    const LearnConfig& l = c.learn(); \
    return (expr);                    \
  }
  r.InRange("learn.policy_net.hidden_width", G(l.policy_net().hidden_width()), 1, 4096);
  r.InRange("learn.policy_net.hidden_layers", G(l.policy_net().hidden_layers()), 1, 16);
  r.InRange("learn.value_net.hidden_width", G(l.value_net().hidden_width()), 1, 4096);
  r.InRange("learn.value_net.hidden_layers", G(l.value_net().hidden_layers()), 1, 16);
  r.InRange("learn.initial_log_std", G(l.initial_log_std()), -5, 2);
  r.Positive("learn.learning_rate", G(l.learning_rate()));
  r.InRange("learn.total_iterations", G(l.total_iterations()), 1, 1e9);
  r.Add(
      "learn.adam_beta1", G(l.adam_beta1()),
      [](const RunConfig& c) { return c.learn().adam_beta1() >= 0 && c.learn().adam_beta1() < 1; },
      "must be in [0, 1)");
  r.Add(
      "learn.adam_beta2", G(l.adam_beta2()),
      [](const RunConfig& c) { return c.learn().adam_beta2() >= 0 && c.learn().adam_beta2() < 1; },
      "must be in [0, 1)");
  r.Positive("learn.adam_epsilon", G(l.adam_epsilon()));
  r.Positive("learn.max_grad_norm", G(l.max_grad_norm()));
  r.InRange("learn.gamma", G(l.gamma()), 0, 1);
  r.InRange("learn.gae_lambda", G(l.gae_lambda()), 0, 1);
  r.Positive("learn.clip_range", G(l.clip_range()));
  r.NonNegative("learn.value_clip_range", G(l.value_clip_range()));
  r.NonNegative("learn.entropy_coef", G(l.entropy_coef()));
  r.NonNegative("learn.value_coef", G(l.value_coef()));
  r.InRange("learn.epochs", G(l.epochs()), 1, 10000);
  r.InRange("learn.num_minibatches", G(l.num_minibatches()), 1, 1e6);
  r.NonNegative("learn.target_kl", G(l.target_kl()));
  r.Positive("learn.observation_clip", G(l.observation_clip()));
  r.InRange("learn.num_envs", G(l.num_envs()), 1, 1e6);
  r.InRange("learn.update_threads", G(l.update_threads()), 1, 256);
  r.InRange("learn.steps_per_rollout", G(l.steps_per_rollout()), 1, 1e6);
  r.InRange("learn.final_learning_rate_fraction", G(l.final_learning_rate_fraction()), 0, 1);
  r.InRange("learn.hard_start_fraction", G(l.hard_start_fraction()), 0, 0.5);
  r.InRange("learn.hard_start_pool_size", G(l.hard_start_pool_size()), 1, 1e6);
  r.InRange("learn.hard_start_max_replays", G(l.hard_start_max_replays()), 1, 1000);
  r.InRange("learn.gamma_ramp_iterations", G(l.gamma_ramp_iterations()), 0, 1e9);
  r.Add(
      "learn.gamma_initial", G(l.gamma_initial()),
      [](const RunConfig& c) {
        const LearnConfig& l = c.learn();
        return l.gamma_initial() >= 0 && l.gamma_initial() < 1 &&
               (l.gamma_ramp_iterations() == 0 || l.gamma_initial() <= l.gamma());
      },
      "must be in [0, 1), and at most learn.gamma when learn.gamma_ramp_iterations > 0");
  r.InRange("learn.imitation_episodes", G(l.imitation_episodes()), 0, 10000);
  r.InRange("learn.imitation_epochs", G(l.imitation_epochs()), 1, 1000);
  r.InRange("learn.imitation_rounds", G(l.imitation_rounds()), 1, 20);
  r.InRange("learn.imitation_action_noise", G(l.imitation_action_noise()), 0, 1);
  r.InRange("learn.imitation_minibatch_rows", G(l.imitation_minibatch_rows()), 1, 1e6);
  r.Add(
      "learn.imitation_learning_rate", G(l.imitation_learning_rate()),
      [](const RunConfig& c) {
        const double v = c.learn().imitation_learning_rate();
        return v > 0 && v <= 1;
      },
      "must be in (0, 1]");
  r.InRange("learn.start_curriculum_iterations", G(l.start_curriculum_iterations()), 0, 1e9);
  r.Add(
      "learn.start_curriculum_initial_scale", G(l.start_curriculum_initial_scale()),
      [](const RunConfig& c) {
        const double v = c.learn().start_curriculum_initial_scale();
        return v > 0 && v <= 1;
      },
      "must be in (0, 1]");
  r.Add(
      "learn.desired_kl", G(l.desired_kl()),
      [](const RunConfig& c) {
        const LearnConfig& l = c.learn();
        return l.desired_kl() == 0 || (l.desired_kl() > 0 && l.algorithm() == ALGORITHM_PPO);
      },
      "must be >= 0, and 0 unless learn.algorithm is ALGORITHM_PPO");
  r.Positive("learn.learning_rate_min", G(l.learning_rate_min()));
  r.Add(
      "learn.learning_rate_max", G(l.learning_rate_max()),
      [](const RunConfig& c) {
        return c.learn().learning_rate_max() >= c.learn().learning_rate_min();
      },
      "must be >= learn.learning_rate_min");
  r.Add(
      "learn.num_minibatches", G(l.num_minibatches()),
      [](const RunConfig& c) {
        const LearnConfig& l = c.learn();
        return static_cast<double>(l.num_envs()) * l.steps_per_rollout() >= l.num_minibatches();
      },
      "must not exceed the batch size num_envs * steps_per_rollout");
#undef G
  return r;
}

}  // namespace truav::config
