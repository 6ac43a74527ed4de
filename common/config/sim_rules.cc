#include <algorithm>
#include <cmath>
#include <tuple>

#include "common/config/rules.h"

namespace truav::config {

// The sim section's rules across fields; every field's own bounds are its (range) in
// config.proto. (The inertia tensor's positive definiteness is checked with the tensor as a
// whole, in the loader.)
RuleSet SimRules() {
  using Getter = RuleSet::Getter;
  RuleSet r;
#define G(expr)                      \
  [](const RunConfig& c) -> double { \
    const SimConfig& s = c.sim();    \
    return (expr);                   \
  }
  r.Add(
      "sim.episode.bounds.z_max_m", G(s.episode().bounds().z_max_m()),
      [](const RunConfig& c) {
        return c.sim().episode().bounds().z_max_m() > c.sim().episode().bounds().z_min_m();
      },
      "must be above sim.episode.bounds.z_min_m");
  r.Add(
      "sim.episode.initial.z_max_dev_m", G(s.episode().initial().z_max_dev_m()),
      [](const RunConfig& c) {
        const Episode& e = c.sim().episode();
        return e.target().z_m() - e.initial().z_max_dev_m() > e.bounds().z_min_m() &&
               e.target().z_m() + e.initial().z_max_dev_m() < e.bounds().z_max_m();
      },
      "initial altitudes (target.z_m +- this) must lie inside the episode bounds");
  r.Add(
      "sim.episode.initial.y_max_abs_m", G(s.episode().initial().y_max_abs_m()),
      [](const RunConfig& c) {
        const Episode& e = c.sim().episode();
        return std::abs(e.target().y_m()) + e.initial().y_max_abs_m() < e.bounds().y_max_abs_m();
      },
      "initial y (target.y_m +- this) must lie inside sim.episode.bounds.y_max_abs_m");
  // REWARD_TRUAV's hold terms: the paper's variants keep Table 3's reward.
  // (Named copies, not structured bindings: clang 14, used for fuzzing, cannot capture those.)
  for (const auto& entry :
       {std::pair<const char*, Getter>{"sim.reward.k_position", G(s.reward().k_position())},
        {"sim.reward.k_speed", G(s.reward().k_speed())},
        {"sim.reward.k_attitude", G(s.reward().k_attitude())},
        {"sim.reward.k_transition_success", G(s.reward().k_transition_success())}}) {
    const char* field = entry.first;
    const Getter get = entry.second;
    r.Add(
        field, get,
        [get](const RunConfig& c) {
          return c.sim().reward().variant() == REWARD_TRUAV || get(c) == 0;
        },
        "must be 0 unless sim.reward.variant is REWARD_TRUAV (the paper's variants keep "
        "Table 3's reward)");
  }
  // sim.disturbances: each part's rules hold when the part is given.
  const auto& D = [](const RunConfig& c) -> const Disturbances& { return c.sim().disturbances(); };
  using Given = RuleSet::Given;
  const Given turbulence = [D](const RunConfig& c) { return D(c).has_turbulence(); };
  const Given gusts = [D](const RunConfig& c) { return D(c).has_gusts(); };
  const Given actuators = [D](const RunConfig& c) { return D(c).has_actuators(); };
  const Given randomisation = [D](const RunConfig& c) { return D(c).has_randomisation(); };
#define DG(expr)                      \
  [D](const RunConfig& c) -> double { \
    const Disturbances& d = D(c);     \
    return (expr);                    \
  }
  r.AddWhen(
      turbulence, "sim.disturbances.turbulence.wind_speed_at_6m_m_s",
      DG(d.turbulence().wind_speed_at_6m_m_s()),
      [D](const RunConfig& c) {
        const Turbulence& t = D(c).turbulence();
        return t.intensity() == TURBULENCE_BY_WIND_SPEED || t.wind_speed_at_6m_m_s() == 0;
      },
      "must be 0 unless intensity is TURBULENCE_BY_WIND_SPEED (the other intensities set "
      "it)");
  r.AddWhen(
      gusts, "sim.disturbances.gusts.duration_max_s", DG(d.gusts().duration_max_s()),
      [D](const RunConfig& c) {
        const Gusts& g = D(c).gusts();
        return g.duration_max_s() >= g.duration_min_s();
      },
      "must be >= sim.disturbances.gusts.duration_min_s");
  r.AddWhen(
      actuators, "sim.disturbances.actuators.failure_efficiency_max",
      DG(d.actuators().failure_efficiency_max()),
      [D](const RunConfig& c) {
        const Actuators& a = D(c).actuators();
        return a.failure_efficiency_max() >= a.failure_efficiency_min();
      },
      "must be >= sim.disturbances.actuators.failure_efficiency_min");
  r.AddWhen(
      actuators, "sim.disturbances.actuators.throttle_levels", DG(d.actuators().throttle_levels()),
      [D](const RunConfig& c) {
        const int n = D(c).actuators().throttle_levels();
        return n == 0 || (n >= 2 && n <= 65536);
      },
      "must be 0 (continuous) or in [2, 65536]");
  for (const auto& entry :
       {std::tuple<const char*, const char*, Getter, Getter>{
            "sim.disturbances.randomisation.mass_scale_min",
            "sim.disturbances.randomisation.mass_scale_max", DG(d.randomisation().mass_scale_min()),
            DG(d.randomisation().mass_scale_max())},
        {"sim.disturbances.randomisation.inertia_scale_min",
         "sim.disturbances.randomisation.inertia_scale_max",
         DG(d.randomisation().inertia_scale_min()), DG(d.randomisation().inertia_scale_max())},
        {"sim.disturbances.randomisation.wheelbase_scale_min",
         "sim.disturbances.randomisation.wheelbase_scale_max",
         DG(d.randomisation().wheelbase_scale_min()),
         DG(d.randomisation().wheelbase_scale_max())}}) {
    const Getter lo = std::get<2>(entry), hi = std::get<3>(entry);
    r.AddWhen(
        randomisation, std::get<1>(entry), hi,
        [lo, hi](const RunConfig& c) { return hi(c) >= lo(c); },
        std::string("must be >= ") + std::get<0>(entry));
  }
  r.AddWhen(
      randomisation, "sim.disturbances.randomisation.cg_offset_max_m",
      DG(d.randomisation().cg_offset_max_m()),
      [D](const RunConfig& c) {
        const double v = D(c).randomisation().cg_offset_max_m();
        const Airframe& a = c.sim().airframe();
        return v <= 0.5 * std::min(a.lx_m(), a.ly_m());
      },
      "must be at most 0.5 min(sim.airframe.lx_m, ly_m)");
#undef DG
#undef G
  return r;
}

}  // namespace truav::config
