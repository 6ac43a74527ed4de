#include <algorithm>
#include <cmath>
#include <tuple>

#include "common/config/rules.h"

namespace truav::config {

RuleSet SimRules() {
  using Getter = RuleSet::Getter;
  RuleSet r;
#define G(expr)                      \
  [](const RunConfig& c) -> double { \
    const SimConfig& s = c.sim();    \
    return (expr);                   \
  }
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
    r.Add(
        field, get, [get](const RunConfig& c) { return std::abs(get(c)) <= 1e4; },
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
  const Given sensors = [D](const RunConfig& c) { return D(c).has_sensor_noise(); };
  const Given actuators = [D](const RunConfig& c) { return D(c).has_actuators(); };
  const Given randomisation = [D](const RunConfig& c) { return D(c).has_randomisation(); };
#define DG(expr)                      \
  [D](const RunConfig& c) -> double { \
    const Disturbances& d = D(c);     \
    return (expr);                    \
  }
  r.InRangeWhen(turbulence, "sim.disturbances.turbulence.wind_speed_at_6m_m_s",
                DG(d.turbulence().wind_speed_at_6m_m_s()), 0, 50);
  r.AddWhen(
      turbulence, "sim.disturbances.turbulence.wind_speed_at_6m_m_s",
      DG(d.turbulence().wind_speed_at_6m_m_s()),
      [D](const RunConfig& c) {
        const Turbulence& t = D(c).turbulence();
        return t.intensity() == TURBULENCE_BY_WIND_SPEED || t.wind_speed_at_6m_m_s() == 0;
      },
      "must be 0 unless intensity is TURBULENCE_BY_WIND_SPEED (the other intensities set "
      "it)");
  r.InRangeWhen(gusts, "sim.disturbances.gusts.probability", DG(d.gusts().probability()), 0, 1);
  r.InRangeWhen(gusts, "sim.disturbances.gusts.amplitude_m_s", DG(d.gusts().amplitude_m_s()), 0,
                50);
  r.AddWhen(
      gusts, "sim.disturbances.gusts.duration_min_s", DG(d.gusts().duration_min_s()),
      [D](const RunConfig& c) { return D(c).gusts().duration_min_s() > 0; }, "must be > 0");
  r.AddWhen(
      gusts, "sim.disturbances.gusts.duration_max_s", DG(d.gusts().duration_max_s()),
      [D](const RunConfig& c) {
        const Gusts& g = D(c).gusts();
        return g.duration_max_s() >= g.duration_min_s() && g.duration_max_s() <= 100;
      },
      "must be in [duration_min_s, 100]");
  for (const auto& entry :
       {std::pair<const char*, Getter>{"sim.disturbances.sensor_noise.position_noise_m",
                                       DG(d.sensor_noise().position_noise_m())},
        {"sim.disturbances.sensor_noise.position_bias_m", DG(d.sensor_noise().position_bias_m())},
        {"sim.disturbances.sensor_noise.velocity_noise_m_s",
         DG(d.sensor_noise().velocity_noise_m_s())},
        {"sim.disturbances.sensor_noise.velocity_bias_m_s",
         DG(d.sensor_noise().velocity_bias_m_s())},
        {"sim.disturbances.sensor_noise.attitude_noise_rad",
         DG(d.sensor_noise().attitude_noise_rad())},
        {"sim.disturbances.sensor_noise.attitude_bias_rad",
         DG(d.sensor_noise().attitude_bias_rad())},
        {"sim.disturbances.sensor_noise.rate_noise_rad_s", DG(d.sensor_noise().rate_noise_rad_s())},
        {"sim.disturbances.sensor_noise.rate_bias_rad_s",
         DG(d.sensor_noise().rate_bias_rad_s())}}) {
    r.InRangeWhen(sensors, entry.first, entry.second, 0, 10);
  }
  r.InRangeWhen(sensors, "sim.disturbances.sensor_noise.delay_steps",
                DG(d.sensor_noise().delay_steps()), 0, 10);
  r.InRangeWhen(actuators, "sim.disturbances.actuators.thrust_scatter",
                DG(d.actuators().thrust_scatter()), 0, 0.5);
  r.InRangeWhen(actuators, "sim.disturbances.actuators.time_constant_scatter",
                DG(d.actuators().time_constant_scatter()), 0, 0.9);
  r.InRangeWhen(actuators, "sim.disturbances.actuators.failure_probability",
                DG(d.actuators().failure_probability()), 0, 1);
  r.InRangeWhen(actuators, "sim.disturbances.actuators.failure_efficiency_min",
                DG(d.actuators().failure_efficiency_min()), 0, 1);
  r.AddWhen(
      actuators, "sim.disturbances.actuators.failure_efficiency_max",
      DG(d.actuators().failure_efficiency_max()),
      [D](const RunConfig& c) {
        const Actuators& a = D(c).actuators();
        return a.failure_efficiency_max() >= a.failure_efficiency_min() &&
               a.failure_efficiency_max() <= 1;
      },
      "must be in [failure_efficiency_min, 1]");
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
    r.InRangeWhen(randomisation, std::get<0>(entry), lo, 0.1, 10);
    r.AddWhen(
        randomisation, std::get<1>(entry), hi,
        [lo, hi](const RunConfig& c) { return hi(c) >= lo(c) && hi(c) <= 10; },
        std::string("must be in [") + (std::get<0>(entry) + 31) + ", 10]");
  }
  r.AddWhen(
      randomisation, "sim.disturbances.randomisation.cg_offset_max_m",
      DG(d.randomisation().cg_offset_max_m()),
      [D](const RunConfig& c) {
        const double v = D(c).randomisation().cg_offset_max_m();
        const Airframe& a = c.sim().airframe();
        return v >= 0 && v <= 0.5 * std::min(a.lx_m(), a.ly_m());
      },
      "must be in [0, 0.5 min(sim.airframe.lx_m, ly_m)]");
  r.InRangeWhen(randomisation, "sim.disturbances.randomisation.aero_scale_max_fraction",
                DG(d.randomisation().aero_scale_max_fraction()), 0, 0.9);
#undef DG
#undef G
  return r;
}

}  // namespace truav::config
