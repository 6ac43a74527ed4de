#include "common/sim/params.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace truav::sim {

double SimParams::hover_action() const {
  double thrust = mass_kg * gravity_m_s2 / 4.0;
  return std::clamp(2.0 * thrust / max_thrust_n - 1.0, -1.0, 1.0);
}

SimParams MakeParams(const config::SimConfig& sim, const Scenario& scenario) {
  SimParams p;
  const auto& a = sim.airframe();
  p.mass_kg = a.mass_kg() * scenario.mass_scale;
  p.inertia_kg_m2 << a.ixx_kg_m2(), a.ixy_kg_m2(), a.ixz_kg_m2(), a.ixy_kg_m2(), a.iyy_kg_m2(),
      a.iyz_kg_m2(), a.ixz_kg_m2(), a.iyz_kg_m2(), a.izz_kg_m2();
  p.inertia_inv = p.inertia_kg_m2.inverse();
  p.gravity_m_s2 = a.gravity_m_s2();
  p.lx_m = a.lx_m() * scenario.wheelbase_scale;
  p.ly_m = a.ly_m() * scenario.wheelbase_scale;
  p.k_m = a.k_m();
  p.max_thrust_n = sim.motors().max_thrust_fraction_of_weight() * a.mass_kg() * a.gravity_m_s2();
  p.motor_tau_s = sim.motors().time_constant_s();
  p.aero = sim.aero();
  p.aspect_ratio = sim.aero().wing_span_m() * sim.aero().wing_span_m() / sim.aero().wing_area_m2();
  p.sin_incidence = std::sin(sim.aero().wing_incidence_rad());
  p.cos_incidence = std::cos(sim.aero().wing_incidence_rad());
  p.dt_s = sim.integration().control_step_s();
  p.substeps = sim.integration().substeps();
  p.step_limit = sim.episode().max_steps();
  p.tilt_schedule = scenario.tilt_schedule != config::TILT_SCHEDULE_UNSPECIFIED
                        ? scenario.tilt_schedule
                        : sim.episode().tilt_schedule();
  p.tilt_duration_s = sim.episode().tilt_duration_s();
  p.wind_W_m_s = {sim.episode().wind_x_m_s(), sim.episode().wind_y_m_s(),
                  sim.episode().wind_z_m_s()};
  p.episode = sim.episode();
  p.reward = sim.reward();
  p.success = sim.success();
  p.disturbances = sim.disturbances();
  return p;
}

SimParams MakeTrainingParams(const config::RunConfig& run) {
  SimParams p = MakeParams(run.sim());
  if (run.dist().train_episode_steps() > 0) p.step_limit = run.dist().train_episode_steps();
  return p;
}

HardStartOptions MakeHardStarts(const config::LearnConfig& learn) {
  HardStartOptions h;
  h.fraction = learn.hard_start_fraction();
  h.capacity = learn.hard_start_pool_size();
  h.max_replays = learn.hard_start_max_replays();
  return h;
}

StartCurriculum MakeStartCurriculum(const config::LearnConfig& learn) {
  StartCurriculum c;
  c.iterations = learn.start_curriculum_iterations();
  c.initial_scale = learn.start_curriculum_initial_scale();
  return c;
}

}  // namespace truav::sim
