// Plain numbers the simulator needs, derived once from a validated SimConfig and a Scenario.
#pragma once

#include <Eigen/Core>

#include "common/sim/start_pool.h"
#include "truav/config.pb.h"

namespace truav::sim {

// Knobs of the paper's adaptability tests (Section 4.3), applied on top of a config.
struct Scenario {
  double mass_scale = 1.0;       // take-off mass x this; motors, inertia unchanged (payload at CoM)
  double wheelbase_scale = 1.0;  // lx and ly x this (diagonal wheelbase scales alike)
  // Overrides the config's tilt schedule when not TILT_SCHEDULE_UNSPECIFIED.
  config::TiltSchedule tilt_schedule = config::TILT_SCHEDULE_UNSPECIFIED;
};

struct SimParams {
  // Rigid body (Eq. 1).
  double mass_kg;
  Eigen::Matrix3d inertia_kg_m2;
  Eigen::Matrix3d inertia_inv;
  double gravity_m_s2;
  // Rotors (Eq. 4).
  double lx_m, ly_m, k_m;
  double max_thrust_n;  // per motor: fraction x NOMINAL weight (config mass, unscaled)
  double motor_tau_s;   // 0 = instant
  // Aerodynamics (Eq. 5), coefficients in the FRD convention.
  config::Aero aero;
  double aspect_ratio;  // b^2 / S
  double sin_incidence, cos_incidence;
  // Integration.
  double dt_s;
  int substeps;
  // Episode. step_limit: the steps after which BatchEnv truncates an episode (the horizon it
  // runs). MakeParams sets it to sim.episode.max_steps, the end of the transition where success
  // is judged; a training run may set another (dist.train_episode_steps), which leaves
  // episode.max_steps() (the transition's end) as it is.
  int step_limit;
  config::TiltSchedule tilt_schedule;
  double tilt_duration_s;
  Eigen::Vector3d wind_W_m_s;
  config::Episode episode;
  config::Reward reward;
  config::Success success;
  // Disturbances and model error (all off when absent); common/sim/disturbances.h applies them.
  config::Disturbances disturbances;

  // The action that holds each motor at a quarter of the (scaled) weight, clipped to [-1, 1].
  double hover_action() const;
};

// Requires a config that passed config::ValidateSimConfig, and scale factors > 0.
SimParams MakeParams(const config::SimConfig& sim, const Scenario& scenario = {});

// The parameters of a training environment: MakeParams(run.sim()) with the training horizon
// (dist.train_episode_steps when set, else sim.episode.max_steps). The actors and the learner's
// warm start by imitation fly these.
SimParams MakeTrainingParams(const config::RunConfig& run);

// The hard starts of a training environment (learn.hard_start_*).
HardStartOptions MakeHardStarts(const config::LearnConfig& learn);

// The start curriculum of a training environment (learn.start_curriculum_*).
StartCurriculum MakeStartCurriculum(const config::LearnConfig& learn);

}  // namespace truav::sim
