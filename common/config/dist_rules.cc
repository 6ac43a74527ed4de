#include <algorithm>
#include <cctype>

#include "common/config/rules.h"

namespace truav::config {

// The dist section's rules across fields, and those an interval cannot say; every field's own
// bounds are its (range) in dist.proto.
RuleSet DistRules() {
  RuleSet r;
#define G(expr)                      \
  [](const RunConfig& c) -> double { \
    const DistConfig& d = c.dist();  \
    return (expr);                   \
  }
  r.Add(
      "dist.max_iterations", G(static_cast<double>(d.max_iterations())),
      [](const RunConfig& c) {
        const DistConfig& d = c.dist();
        return d.max_iterations() > 0 || d.max_env_steps() > 0 || d.max_wall_time_s() > 0;
      },
      "at least one of max_iterations, max_env_steps, max_wall_time_s must be > 0");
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
  r.Add(
      "dist.stop_at_criterion.seed", S(static_cast<double>(s.seed())),
      [](const RunConfig& c) { return c.dist().stop_at_criterion().seed() != 0; },
      "must not be 0, truav-eval's default test seed: validate on other starts than the test");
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
