// Every part of sim.disturbances on (the body of a `disturbances { ... }` section, text format),
// stronger than the robust controller trains with: the disturbance tests' and the simulator
// benchmark's "everything on".
#pragma once

namespace truav::testing {

inline constexpr const char* kAllDisturbances =
    "turbulence { intensity: TURBULENCE_MODERATE wind_speed_at_6m_m_s: 0 } "
    "gusts { probability: 0.5 amplitude_m_s: 3 duration_min_s: 0.5 duration_max_s: 2 } "
    "sensor_noise { position_noise_m: 0.1 position_bias_m: 0.1 velocity_noise_m_s: 0.1 "
    "  velocity_bias_m_s: 0.05 attitude_noise_rad: 0.01 attitude_bias_rad: 0.01 "
    "  rate_noise_rad_s: 0.02 rate_bias_rad_s: 0.005 delay_steps: 1 } "
    "actuators { thrust_scatter: 0.05 time_constant_scatter: 0.2 failure_probability: 0.5 "
    "  failure_efficiency_min: 0.5 failure_efficiency_max: 1 throttle_levels: 256 } "
    "randomisation { mass_scale_min: 0.7 mass_scale_max: 1.3 inertia_scale_min: 0.8 "
    "  inertia_scale_max: 1.2 wheelbase_scale_min: 0.7 wheelbase_scale_max: 1.5 "
    "  cg_offset_max_m: 0.02 aero_scale_max_fraction: 0.2 random_tilt_schedule: true }";

}  // namespace truav::testing
