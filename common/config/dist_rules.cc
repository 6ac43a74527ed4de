#include <algorithm>
#include <cctype>

#include "common/config/rules.h"

namespace truav::config {

RuleSet DistRules() {
  RuleSet r;
#define G(expr)                      \
  [](const RunConfig& c) -> double { \
    const DistConfig& d = c.dist();  \
    return (expr);                   \
  }
  r.InRange("dist.envs_per_actor", G(d.envs_per_actor()), 1, 65536);
  r.InRange("dist.max_policy_lag", G(d.max_policy_lag()), 0, 1000);
  r.InRange("dist.weights_wait_timeout_s", G(d.weights_wait_timeout_s()), 0.1, 3600);
  r.InRange("dist.status_period_s", G(d.status_period_s()), 0.05, 3600);
  r.Positive("dist.actor_timeout_s", G(d.actor_timeout_s()));
  r.InRange("dist.checkpoint_every_iterations", G(d.checkpoint_every_iterations()), 1, 1e9);
  r.InRange("dist.keep_policy_every_iterations", G(d.keep_policy_every_iterations()), 0, 1e9);
  r.InRange("dist.train_episode_steps", G(d.train_episode_steps()), 0, 100000);
  r.NonNegative("dist.max_iterations", G(static_cast<double>(d.max_iterations())));
  r.NonNegative("dist.max_env_steps", G(static_cast<double>(d.max_env_steps())));
  r.NonNegative("dist.max_wall_time_s", G(d.max_wall_time_s()));
  r.Add(
      "dist.max_iterations", G(static_cast<double>(d.max_iterations())),
      [](const RunConfig& c) {
        const DistConfig& d = c.dist();
        return d.max_iterations() > 0 || d.max_env_steps() > 0 || d.max_wall_time_s() > 0;
      },
      "at least one of max_iterations, max_env_steps, max_wall_time_s must be > 0");
  r.InRange("dist.domain_id", G(d.domain_id()), 0, 232);
  r.Add(
      "dist.run_tag", G(static_cast<double>(d.run_tag().size())),
      [](const RunConfig& c) {
        const std::string& t = c.dist().run_tag();
        return !t.empty() && t.size() <= 64 && std::all_of(t.begin(), t.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
        });
      },
      "must be 1 to 64 characters of [A-Za-z0-9_] (the value quoted is its length)");
#define S(expr)                                              \
  [](const RunConfig& c) -> double {                         \
    const StopAtCriterion& s = c.dist().stop_at_criterion(); \
    return (expr);                                           \
  }
  r.InRange("dist.stop_at_criterion.every_iterations", S(s.every_iterations()), 0, 1e9);
  r.InRange("dist.stop_at_criterion.episodes", S(s.episodes()), 1, 1e6);
  r.Add(
      "dist.stop_at_criterion.seed", S(static_cast<double>(s.seed())),
      [](const RunConfig& c) { return c.dist().stop_at_criterion().seed() != 0; },
      "must not be 0, truav-eval's default test seed: validate on other starts than the test");
  r.InRange("dist.stop_at_criterion.min_success_rate", S(s.min_success_rate()), 0, 1);
  r.Positive("dist.stop_at_criterion.max_mean_abs_angle_deg", S(s.max_mean_abs_angle_deg()));
  r.Add(
      "dist.stop_at_criterion.max_mean_speed_m_s", S(s.max_mean_speed_m_s()),
      [](const RunConfig& c) {
        const StopAtCriterion& s = c.dist().stop_at_criterion();
        return s.max_mean_speed_m_s() >= s.min_mean_speed_m_s();
      },
      "must be >= dist.stop_at_criterion.min_mean_speed_m_s");
#undef S
#undef G
  return r;
}

}  // namespace truav::config
