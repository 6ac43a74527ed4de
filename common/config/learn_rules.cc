#include "common/config/rules.h"

namespace truav::config {

// The learn section's rules across fields; every field's own bounds are its (range) in
// learn.proto.
RuleSet LearnRules() {
  RuleSet r;
#define G(expr)                       \
  [](const RunConfig& c) -> double {  \
    const LearnConfig& l = c.learn(); \
    return (expr);                    \
  }
  r.Add(
      "learn.gamma_initial", G(l.gamma_initial()),
      [](const RunConfig& c) {
        const LearnConfig& l = c.learn();
        return l.gamma_ramp_iterations() == 0 || l.gamma_initial() <= l.gamma();
      },
      "must be at most learn.gamma when learn.gamma_ramp_iterations > 0");
  r.Add(
      "learn.desired_kl", G(l.desired_kl()),
      [](const RunConfig& c) {
        const LearnConfig& l = c.learn();
        return l.desired_kl() == 0 || l.algorithm() == ALGORITHM_PPO;
      },
      "must be 0 unless learn.algorithm is ALGORITHM_PPO");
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
