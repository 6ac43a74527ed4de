#include <cmath>

#include "common/config/rules.h"

namespace truav::config {

RuleSet SimRules() {
  using Getter = RuleSet::Getter;
  RuleSet r;
#define G(expr) [](const RunConfig& c) -> double { const SimConfig& s = c.sim(); return (expr); }
  r.Positive("sim.airframe.mass_kg", G(s.airframe().mass_kg()));
  r.Positive("sim.airframe.lx_m", G(s.airframe().lx_m()));
  r.Positive("sim.airframe.ly_m", G(s.airframe().ly_m()));
  r.NonNegative("sim.airframe.k_m", G(s.airframe().k_m()));
  r.Positive("sim.airframe.gravity_m_s2", G(s.airframe().gravity_m_s2()));
  r.NonNegative("sim.aero.air_density_kg_m3", G(s.aero().air_density_kg_m3()));
  r.Positive("sim.aero.wing_area_m2", G(s.aero().wing_area_m2()));
  r.Positive("sim.aero.wing_span_m", G(s.aero().wing_span_m()));
  r.Positive("sim.aero.wing_chord_m", G(s.aero().wing_chord_m()));
  r.Positive("sim.aero.oswald_efficiency", G(s.aero().oswald_efficiency()));
  r.Positive("sim.aero.stall_alpha0_rad", G(s.aero().stall_alpha0_rad()));
  r.Positive("sim.aero.stall_blend_rate", G(s.aero().stall_blend_rate()));
  r.InRange("sim.aero.wing_incidence_rad", G(s.aero().wing_incidence_rad()), -0.5, 0.5);
  r.Positive("sim.motors.max_thrust_fraction_of_weight",
             G(s.motors().max_thrust_fraction_of_weight()));
  r.NonNegative("sim.motors.time_constant_s", G(s.motors().time_constant_s()));
  r.Positive("sim.integration.control_step_s", G(s.integration().control_step_s()));
  r.InRange("sim.integration.substeps", G(s.integration().substeps()), 1, 1000);
  r.InRange("sim.episode.max_steps", G(s.episode().max_steps()), 1, 100000);
  r.Positive("sim.episode.tilt_duration_s", G(s.episode().tilt_duration_s()));
  // Pitch must stay away from the Euler singularity at +-90 deg.
  r.InRange("sim.episode.initial.euler_max_abs_rad", G(s.episode().initial().euler_max_abs_rad()),
            0, 1.5);
  r.NonNegative("sim.episode.initial.velocity_max_abs_m_s",
                G(s.episode().initial().velocity_max_abs_m_s()));
  r.NonNegative("sim.episode.initial.y_max_abs_m", G(s.episode().initial().y_max_abs_m()));
  r.NonNegative("sim.episode.initial.z_max_dev_m", G(s.episode().initial().z_max_dev_m()));
  r.Positive("sim.episode.target.speed_m_s", G(s.episode().target().speed_m_s()));
  r.Add("sim.episode.bounds.z_max_m", G(s.episode().bounds().z_max_m()),
        [](const RunConfig& c) {
          return c.sim().episode().bounds().z_max_m() > c.sim().episode().bounds().z_min_m();
        },
        "must be above sim.episode.bounds.z_min_m");
  r.Add("sim.episode.initial.z_max_dev_m", G(s.episode().initial().z_max_dev_m()),
        [](const RunConfig& c) {
          const Episode& e = c.sim().episode();
          return e.target().z_m() - e.initial().z_max_dev_m() > e.bounds().z_min_m() &&
                 e.target().z_m() + e.initial().z_max_dev_m() < e.bounds().z_max_m();
        },
        "initial altitudes (target.z_m +- this) must lie inside the episode bounds");
  r.Add("sim.episode.initial.y_max_abs_m", G(s.episode().initial().y_max_abs_m()),
        [](const RunConfig& c) {
          const Episode& e = c.sim().episode();
          return std::abs(e.target().y_m()) + e.initial().y_max_abs_m() < e.bounds().y_max_abs_m();
        },
        "initial y (target.y_m +- this) must lie inside sim.episode.bounds.y_max_abs_m");
  r.Positive("sim.episode.bounds.roll_pitch_max_abs_rad",
             G(s.episode().bounds().roll_pitch_max_abs_rad()));
  r.Positive("sim.episode.bounds.body_rate_max_rad_s",
             G(s.episode().bounds().body_rate_max_rad_s()));
  r.NonNegative("sim.success.euler_max_abs_rad", G(s.success().euler_max_abs_rad()));
  r.NonNegative("sim.success.z_max_dev_m", G(s.success().z_max_dev_m()));
  r.NonNegative("sim.success.y_max_abs_m", G(s.success().y_max_abs_m()));
  // Plausible ranges for a small UAV model, far beyond any airframe truav is meant for: finite but
  // absurd values (a mass of 1e300 kg, a step of 1e6 s) would only give NaN results.
  r.InRange("sim.airframe.mass_kg", G(s.airframe().mass_kg()), 1e-3, 1e4);
  // (Positive definiteness of the inertia tensor is checked with the tensor as a whole.)
  // (Named copies, not structured bindings: clang 14, used for fuzzing, cannot capture those.)
  for (const auto& entry :
       {std::pair<const char*, Getter>{"sim.airframe.ixx_kg_m2", G(s.airframe().ixx_kg_m2())},
        {"sim.airframe.iyy_kg_m2", G(s.airframe().iyy_kg_m2())},
        {"sim.airframe.izz_kg_m2", G(s.airframe().izz_kg_m2())}}) {
    const char* field = entry.first;
    const Getter get = entry.second;
    r.Add(field, get, [get](const RunConfig& c) { return std::abs(get(c)) <= 1e4; },
          "must be at most 10000 in magnitude");
  }
  r.InRange("sim.airframe.lx_m", G(s.airframe().lx_m()), 1e-3, 100);
  r.InRange("sim.airframe.ly_m", G(s.airframe().ly_m()), 1e-3, 100);
  r.InRange("sim.airframe.k_m", G(s.airframe().k_m()), 0, 10);
  r.InRange("sim.airframe.gravity_m_s2", G(s.airframe().gravity_m_s2()), 0.1, 100);
  r.InRange("sim.aero.air_density_kg_m3", G(s.aero().air_density_kg_m3()), 0, 100);
  r.InRange("sim.aero.wing_area_m2", G(s.aero().wing_area_m2()), 1e-4, 1e3);
  r.InRange("sim.aero.wing_span_m", G(s.aero().wing_span_m()), 1e-3, 100);
  r.InRange("sim.aero.wing_chord_m", G(s.aero().wing_chord_m()), 1e-3, 100);
  r.InRange("sim.motors.max_thrust_fraction_of_weight",
            G(s.motors().max_thrust_fraction_of_weight()), 1e-3, 100);
  r.InRange("sim.motors.time_constant_s", G(s.motors().time_constant_s()), 0, 10);
  r.InRange("sim.integration.control_step_s", G(s.integration().control_step_s()), 1e-5, 1);
  r.InRange("sim.episode.tilt_duration_s", G(s.episode().tilt_duration_s()), 1e-3, 1e4);
  // REWARD_TRUAV's hold terms: bounded and >= 0; the paper's variants keep Table 3's reward.
  r.Positive("sim.reward.position_scale_m", G(s.reward().position_scale_m()));
  r.Positive("sim.reward.speed_scale_m_s", G(s.reward().speed_scale_m_s()));
  r.Positive("sim.reward.attitude_scale_rad", G(s.reward().attitude_scale_rad()));
  for (const auto& entry :
       {std::pair<const char*, Getter>{"sim.reward.k_position", G(s.reward().k_position())},
        {"sim.reward.k_speed", G(s.reward().k_speed())},
        {"sim.reward.k_attitude", G(s.reward().k_attitude())},
        {"sim.reward.k_transition_success", G(s.reward().k_transition_success())}}) {
    const char* field = entry.first;
    const Getter get = entry.second;
    r.NonNegative(field, get);
    r.Add(field, get,
          [get](const RunConfig& c) {
            return c.sim().reward().variant() == REWARD_TRUAV || get(c) == 0;
          },
          "must be 0 unless sim.reward.variant is REWARD_TRUAV (the paper's variants keep "
          "Table 3's reward)");
  }
#undef G
  return r;
}

}  // namespace truav::config
