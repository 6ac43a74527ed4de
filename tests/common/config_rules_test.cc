// Every validation of the sim, learn, dist and control sections, the ranges of the schema and the
// rules across fields, pinned from one table: for each a value just past its limit is refused,
// naming the field and the requirement, and the value at the limit is accepted. A range or a rule
// that no row refuses, or a field that no row accepts, fails
// EveryRuleHasARefusingAndAnAcceptingRow, so a new range or rule needs its rows here (a range's
// bounds are also walked generically, tests/common/config_ranges_test.cc).
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/config/ranges.h"
#include "common/config/rules.h"

namespace truav::config {
namespace {

// One rule's limit: `field` (dotted, from RunConfig) set to `refused` must be refused by a rule
// on `field`, and set to `accepted` must load. `extra` (text format) is merged first, for rules
// that relate two fields.
struct Row {
  std::string field;
  std::string refused;
  std::string accepted;
  std::string extra = "";
};

const std::string kNotTruav =
    "sim { reward { variant: REWARD_PROPOSED k_position: 0 k_speed: 0 k_attitude: 0 "
    "k_transition_success: 0 } }";
const std::string kBigInertia =
    "sim { airframe { ixx_kg_m2: 10000 iyy_kg_m2: 10000 izz_kg_m2: 10000 } }";

// For the control rows that relate two fields.
const std::string kShortKnots = "control { mpc { knot_steps: 1 replan_steps: 1 } }";
const std::string kLongHorizon = "control { mpc { horizon_steps: 1000 } }";
const std::string kAllElite = "control { feasibility { elite_fraction: 1 } }";

// Complete, valid disturbance parts, for the rows of their fields (a part that is given must give
// every field).
const std::string kTurbulence =
    "sim { disturbances { turbulence { intensity: TURBULENCE_BY_WIND_SPEED "
    "wind_speed_at_6m_m_s: 5 } } }";
const std::string kTurbulenceModerate =
    "sim { disturbances { turbulence { intensity: TURBULENCE_MODERATE "
    "wind_speed_at_6m_m_s: 0 } } }";
const std::string kGusts =
    "sim { disturbances { gusts { probability: 0.5 amplitude_m_s: 3 duration_min_s: 1 "
    "duration_max_s: 2 } } }";
const std::string kSensors =
    "sim { disturbances { sensor_noise { position_noise_m: 0.01 position_bias_m: 0.01 "
    "velocity_noise_m_s: 0.01 velocity_bias_m_s: 0.01 attitude_noise_rad: 0.01 "
    "attitude_bias_rad: 0.01 rate_noise_rad_s: 0.01 rate_bias_rad_s: 0.01 delay_steps: 1 } } }";
const std::string kActuators =
    "sim { disturbances { actuators { thrust_scatter: 0.1 time_constant_scatter: 0.1 "
    "failure_probability: 0.5 failure_efficiency_min: 0.5 failure_efficiency_max: 1 "
    "throttle_levels: 0 } } }";
const std::string kRandomisation =
    "sim { disturbances { randomisation { mass_scale_min: 0.8 mass_scale_max: 1.2 "
    "inertia_scale_min: 0.8 inertia_scale_max: 1.2 wheelbase_scale_min: 0.8 "
    "wheelbase_scale_max: 1.2 cg_offset_max_m: 0.01 aero_scale_max_fraction: 0.1 "
    "random_tilt_schedule: false } } }";

const std::vector<Row>& Rows() {
  static const std::vector<Row> rows = {
      // sim.airframe
      {"sim.airframe.mass_kg", "0", "0.001"},
      {"sim.airframe.mass_kg", "0.000999", "0.001"},
      {"sim.airframe.mass_kg", "10000.1", "10000"},
      {"sim.airframe.ixx_kg_m2", "10000.1", "10000", kBigInertia},
      {"sim.airframe.iyy_kg_m2", "10000.1", "10000", kBigInertia},
      {"sim.airframe.izz_kg_m2", "10000.1", "10000", kBigInertia},
      {"sim.airframe.lx_m", "0", "0.001"},
      {"sim.airframe.lx_m", "0.0009", "0.001"},
      {"sim.airframe.lx_m", "100.1", "100"},
      {"sim.airframe.ly_m", "0", "0.001"},
      {"sim.airframe.ly_m", "0.0009", "0.001"},
      {"sim.airframe.ly_m", "100.1", "100"},
      {"sim.airframe.k_m", "-0.001", "0"},
      {"sim.airframe.k_m", "10.01", "10"},
      {"sim.airframe.gravity_m_s2", "0", "0.1"},
      {"sim.airframe.gravity_m_s2", "0.09", "0.1"},
      {"sim.airframe.gravity_m_s2", "100.1", "100"},
      // sim.aero
      {"sim.aero.air_density_kg_m3", "-0.1", "0"},
      {"sim.aero.air_density_kg_m3", "100.1", "100"},
      {"sim.aero.wing_area_m2", "0", "0.0001"},
      {"sim.aero.wing_area_m2", "0.00009", "0.0001"},
      {"sim.aero.wing_area_m2", "1000.1", "1000"},
      {"sim.aero.wing_span_m", "0", "0.001"},
      {"sim.aero.wing_span_m", "0.0009", "0.001"},
      {"sim.aero.wing_span_m", "100.1", "100"},
      {"sim.aero.wing_chord_m", "0", "0.001"},
      {"sim.aero.wing_chord_m", "0.0009", "0.001"},
      {"sim.aero.wing_chord_m", "100.1", "100"},
      {"sim.aero.oswald_efficiency", "0", "0.01"},
      {"sim.aero.stall_alpha0_rad", "0", "0.01"},
      {"sim.aero.stall_blend_rate", "0", "0.01"},
      {"sim.aero.wing_incidence_rad", "-0.51", "-0.5"},
      {"sim.aero.wing_incidence_rad", "0.51", "0.5"},
      // sim.motors, sim.integration
      {"sim.motors.max_thrust_fraction_of_weight", "0", "0.001"},
      {"sim.motors.max_thrust_fraction_of_weight", "0.0009", "0.001"},
      {"sim.motors.max_thrust_fraction_of_weight", "100.1", "100"},
      {"sim.motors.time_constant_s", "-0.001", "0"},
      {"sim.motors.time_constant_s", "10.1", "10"},
      {"sim.integration.control_step_s", "0", "0.00001"},
      {"sim.integration.control_step_s", "0.000009", "0.00001"},
      {"sim.integration.control_step_s", "1.01", "1"},
      {"sim.integration.substeps", "0", "1"},
      {"sim.integration.substeps", "1001", "1000"},
      // sim.episode
      {"sim.episode.max_steps", "0", "1"},
      {"sim.episode.max_steps", "100001", "100000"},
      {"sim.episode.tilt_duration_s", "0", "0.001"},
      {"sim.episode.tilt_duration_s", "0.0009", "0.001"},
      {"sim.episode.tilt_duration_s", "10000.1", "10000"},
      {"sim.episode.initial.euler_max_abs_rad", "-0.01", "0"},
      {"sim.episode.initial.euler_max_abs_rad", "1.51", "1.5"},
      {"sim.episode.initial.velocity_max_abs_m_s", "-0.01", "0"},
      {"sim.episode.initial.y_max_abs_m", "-0.01", "0"},
      // |target.y_m| + initial.y_max_abs_m < bounds.y_max_abs_m (0 + y < 10)
      {"sim.episode.initial.y_max_abs_m", "10", "9.99"},
      {"sim.episode.initial.z_max_dev_m", "-0.01", "0"},
      // target.z_m -+ initial.z_max_dev_m inside (z_min_m, z_max_m) = (0, 15) around 5
      {"sim.episode.initial.z_max_dev_m", "5", "4.99"},
      {"sim.episode.target.speed_m_s", "0", "0.01"},
      // above z_min_m (0); the target and the initial band moved down so that it fits
      {"sim.episode.bounds.z_max_m", "0", "0.001",
       "sim { episode { target { z_m: 0.0005 } initial { z_max_dev_m: 0 } } }"},
      {"sim.episode.bounds.roll_pitch_max_abs_rad", "0", "0.01"},
      {"sim.episode.bounds.body_rate_max_rad_s", "0", "0.01"},
      // sim.success
      {"sim.success.euler_max_abs_rad", "-0.01", "0"},
      {"sim.success.z_max_dev_m", "-0.01", "0"},
      {"sim.success.y_max_abs_m", "-0.01", "0"},
      // sim.reward (the default config uses REWARD_TRUAV)
      {"sim.reward.position_scale_m", "0", "0.01"},
      {"sim.reward.speed_scale_m_s", "0", "0.01"},
      {"sim.reward.attitude_scale_rad", "0", "0.01"},
      {"sim.reward.k_position", "-0.01", "0"},
      {"sim.reward.k_speed", "-0.01", "0"},
      {"sim.reward.k_attitude", "-0.01", "0"},
      {"sim.reward.k_transition_success", "-0.01", "0"},
      {"sim.reward.k_position", "0.01", "0", kNotTruav},
      {"sim.reward.k_speed", "0.01", "0", kNotTruav},
      {"sim.reward.k_attitude", "0.01", "0", kNotTruav},
      {"sim.reward.k_transition_success", "0.01", "0", kNotTruav},
      // sim.disturbances (each row on a complete part: a part that is given gives every field)
      {"sim.disturbances.turbulence.wind_speed_at_6m_m_s", "50.1", "50", kTurbulence},
      {"sim.disturbances.turbulence.wind_speed_at_6m_m_s", "-0.1", "0", kTurbulence},
      {"sim.disturbances.turbulence.wind_speed_at_6m_m_s", "1", "0", kTurbulenceModerate},
      {"sim.disturbances.nominal_episode_fraction", "-0.01", "0", ""},
      {"sim.disturbances.nominal_episode_fraction", "1.01", "1", ""},
      {"sim.disturbances.gusts.probability", "-0.01", "0", kGusts},
      {"sim.disturbances.gusts.probability", "1.01", "1", kGusts},
      {"sim.disturbances.gusts.amplitude_m_s", "50.1", "50", kGusts},
      {"sim.disturbances.gusts.amplitude_m_s", "-0.1", "0", kGusts},
      {"sim.disturbances.gusts.duration_min_s", "0", "0.001", kGusts},
      {"sim.disturbances.gusts.duration_max_s", "0.9", "1", kGusts},
      {"sim.disturbances.gusts.duration_max_s", "100.1", "100", kGusts},
      {"sim.disturbances.sensor_noise.position_noise_m", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.position_noise_m", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.position_bias_m", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.position_bias_m", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.velocity_noise_m_s", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.velocity_noise_m_s", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.velocity_bias_m_s", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.velocity_bias_m_s", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.attitude_noise_rad", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.attitude_noise_rad", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.attitude_bias_rad", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.attitude_bias_rad", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.rate_noise_rad_s", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.rate_noise_rad_s", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.rate_bias_rad_s", "10.1", "10", kSensors},
      {"sim.disturbances.sensor_noise.rate_bias_rad_s", "-0.001", "0", kSensors},
      {"sim.disturbances.sensor_noise.delay_steps", "11", "10", kSensors},
      {"sim.disturbances.sensor_noise.delay_steps", "-1", "0", kSensors},
      {"sim.disturbances.actuators.thrust_scatter", "0.51", "0.5", kActuators},
      {"sim.disturbances.actuators.time_constant_scatter", "0.91", "0.9", kActuators},
      {"sim.disturbances.actuators.failure_probability", "1.01", "1", kActuators},
      {"sim.disturbances.actuators.failure_efficiency_min", "-0.01", "0", kActuators},
      {"sim.disturbances.actuators.failure_efficiency_max", "0.49", "0.5", kActuators},
      {"sim.disturbances.actuators.failure_efficiency_max", "1.01", "1", kActuators},
      {"sim.disturbances.actuators.throttle_levels", "1", "2", kActuators},
      {"sim.disturbances.actuators.throttle_levels", "65537", "65536", kActuators},
      {"sim.disturbances.randomisation.mass_scale_min", "0.09", "0.1", kRandomisation},
      {"sim.disturbances.randomisation.mass_scale_max", "0.79", "0.8", kRandomisation},
      {"sim.disturbances.randomisation.mass_scale_max", "10.1", "10", kRandomisation},
      {"sim.disturbances.randomisation.inertia_scale_min", "0.09", "0.1", kRandomisation},
      {"sim.disturbances.randomisation.inertia_scale_max", "0.79", "0.8", kRandomisation},
      {"sim.disturbances.randomisation.inertia_scale_max", "10.1", "10", kRandomisation},
      {"sim.disturbances.randomisation.wheelbase_scale_min", "0.09", "0.1", kRandomisation},
      {"sim.disturbances.randomisation.wheelbase_scale_max", "0.79", "0.8", kRandomisation},
      {"sim.disturbances.randomisation.wheelbase_scale_max", "10.1", "10", kRandomisation},
      {"sim.disturbances.randomisation.cg_offset_max_m", "0.126", "0.125", kRandomisation},
      {"sim.disturbances.randomisation.cg_offset_max_m", "-0.001", "0", kRandomisation},
      {"sim.disturbances.randomisation.aero_scale_max_fraction", "0.91", "0.9", kRandomisation},
      // learn
      {"learn.policy_net.hidden_width", "0", "1"},
      {"learn.policy_net.hidden_width", "4097", "4096"},
      {"learn.policy_net.hidden_layers", "0", "1"},
      {"learn.policy_net.hidden_layers", "17", "16"},
      {"learn.value_net.hidden_width", "0", "1"},
      {"learn.value_net.hidden_width", "4097", "4096"},
      {"learn.value_net.hidden_layers", "0", "1"},
      {"learn.value_net.hidden_layers", "17", "16"},
      {"learn.initial_log_std", "-5.01", "-5"},
      {"learn.initial_log_std", "2.01", "2"},
      {"learn.learning_rate", "0", "1e-12"},
      {"learn.total_iterations", "0", "1"},
      {"learn.total_iterations", "1000000001", "1000000000"},
      {"learn.adam_beta1", "-0.01", "0"},
      {"learn.adam_beta1", "1", "0.999999"},
      {"learn.adam_beta2", "-0.01", "0"},
      {"learn.adam_beta2", "1", "0.999999"},
      {"learn.adam_epsilon", "0", "1e-12"},
      {"learn.max_grad_norm", "0", "1e-6"},
      {"learn.gamma", "-0.01", "0"},
      {"learn.gamma", "1.01", "1"},
      {"learn.gae_lambda", "-0.01", "0"},
      {"learn.gae_lambda", "1.01", "1"},
      {"learn.clip_range", "0", "1e-6"},
      {"learn.value_clip_range", "-0.01", "0"},
      {"learn.entropy_coef", "-0.01", "0"},
      {"learn.value_coef", "-0.01", "0"},
      {"learn.epochs", "0", "1"},
      {"learn.epochs", "10001", "10000"},
      {"learn.num_minibatches", "0", "1"},
      // at most 1e6, and at most the batch num_envs * steps_per_rollout (5000 * 200 = 1e6)
      {"learn.num_minibatches", "1000001", "1000000", "learn { num_envs: 5000 }"},
      {"learn.num_minibatches", "25601", "25600"},  // 128 * 200
      {"learn.target_kl", "-0.01", "0"},
      {"learn.observation_clip", "0", "0.01"},
      {"learn.num_envs", "0", "1"},
      {"learn.num_envs", "1000001", "1000000"},
      {"learn.update_threads", "0", "1"},
      {"learn.update_threads", "257", "256"},
      {"learn.steps_per_rollout", "0", "1"},
      {"learn.steps_per_rollout", "1000001", "1000000"},
      {"learn.final_learning_rate_fraction", "-0.01", "0"},
      {"learn.final_learning_rate_fraction", "1.01", "1"},
      {"learn.hard_start_fraction", "-0.01", "0"},
      {"learn.hard_start_fraction", "0.51", "0.5"},
      {"learn.hard_start_pool_size", "0", "1"},
      {"learn.hard_start_pool_size", "1000001", "1000000"},
      {"learn.hard_start_max_replays", "0", "1"},
      {"learn.hard_start_max_replays", "1001", "1000"},
      {"learn.start_curriculum_iterations", "-1", "0"},
      {"learn.start_curriculum_iterations", "1000000001", "1000000000"},
      {"learn.start_curriculum_initial_scale", "0", "1e-6"},
      {"learn.start_curriculum_initial_scale", "1.01", "1"},
      {"learn.gamma_ramp_iterations", "-1", "0"},
      {"learn.gamma_ramp_iterations", "1000000001", "1000000000"},
      {"learn.gamma_initial", "-0.1", "0"},
      {"learn.gamma_initial", "1", "0.999"},
      // with a ramp, at most gamma
      {"learn.gamma_initial", "0.951", "0.95", "learn { gamma: 0.95 gamma_ramp_iterations: 10 }"},
      {"learn.imitation_episodes", "-1", "0"},
      {"learn.imitation_episodes", "10001", "10000"},
      {"learn.imitation_epochs", "0", "1"},
      {"learn.imitation_epochs", "1001", "1000"},
      {"learn.imitation_minibatch_rows", "0", "1"},
      {"learn.imitation_minibatch_rows", "1000001", "1000000"},
      {"learn.imitation_learning_rate", "0", "1e-9"},
      {"learn.imitation_learning_rate", "1.01", "1"},
      {"learn.imitation_action_noise", "-0.01", "0"},
      {"learn.imitation_action_noise", "1.01", "1"},
      {"learn.imitation_rounds", "0", "1"},
      {"learn.imitation_rounds", "21", "20"},
      {"learn.desired_kl", "-0.01", "0"},
      // only for PPO: A2C refuses any desired KL but 0
      {"learn.desired_kl", "0.01", "0", "learn { algorithm: ALGORITHM_A2C }"},
      {"learn.learning_rate_min", "0", "1e-12"},
      {"learn.learning_rate_max", "0.5e-5", "1e-5"},  // >= learning_rate_min (1e-5)
      // dist
      {"dist.envs_per_actor", "0", "1"},
      {"dist.envs_per_actor", "65537", "65536"},
      {"dist.max_policy_lag", "-1", "0"},
      {"dist.max_policy_lag", "1001", "1000"},
      {"dist.weights_wait_timeout_s", "0.09", "0.1"},
      {"dist.weights_wait_timeout_s", "3600.1", "3600"},
      {"dist.status_period_s", "0.049", "0.05"},
      {"dist.status_period_s", "3600.1", "3600"},
      {"dist.actor_timeout_s", "0", "0.01"},
      {"dist.checkpoint_every_iterations", "0", "1"},
      {"dist.checkpoint_every_iterations", "1000000001", "1000000000"},
      {"dist.keep_policy_every_iterations", "-1", "0"},
      {"dist.keep_policy_every_iterations", "1000000001", "1000000000"},
      {"dist.train_episode_steps", "-1", "0"},
      {"dist.train_episode_steps", "100001", "100000"},
      {"dist.max_iterations", "-1", "0"},
      {"dist.max_env_steps", "-1", "0"},
      {"dist.max_wall_time_s", "-0.1", "0"},
      // one of the three stopping limits must be set
      {"dist.max_iterations", "0", "1", "dist { max_env_steps: 0 max_wall_time_s: 0 }"},
      {"dist.domain_id", "233", "232"},  // unsigned: below 0 is a syntax error
      {"dist.run_tag", "\"bad tag\"", fmt::format("\"{}\"", std::string(64, 'a'))},
      {"dist.run_tag", fmt::format("\"{}\"", std::string(65, 'a')), "\"a\""},
      {"dist.run_tag", "\"\"", "\"_\""},
      {"dist.stop_at_criterion.every_iterations", "-1", "0"},
      {"dist.stop_at_criterion.every_iterations", "1000000001", "1000000000"},
      {"dist.stop_at_criterion.stop_success_rate", "-0.01", "0"},
      {"dist.stop_at_criterion.stop_success_rate", "1.01", "1"},
      {"dist.stop_at_criterion.episodes", "0", "1"},
      {"dist.stop_at_criterion.episodes", "1000001", "1000000"},
      {"dist.stop_at_criterion.seed", "0", "1"},
      {"dist.stop_at_criterion.min_success_rate", "-0.01", "0"},
      {"dist.stop_at_criterion.min_success_rate", "1.01", "1"},
      {"dist.stop_at_criterion.max_mean_abs_angle_deg", "0", "0.01"},
      // at least min_mean_speed_m_s (9)
      {"dist.stop_at_criterion.max_mean_speed_m_s", "8.99", "9"},
      // control.mpc
      {"control.mpc.samples", "1", "2"},
      {"control.mpc.samples", "65537", "65536"},
      {"control.mpc.horizon_steps", "0", "1", kShortKnots},
      {"control.mpc.horizon_steps", "1001", "1000"},
      {"control.mpc.iterations", "0", "1"},
      {"control.mpc.iterations", "101", "100"},
      {"control.mpc.temperature", "0", "0.001"},
      {"control.mpc.temperature", "100.1", "100"},
      {"control.mpc.noise_std", "0", "0.001"},
      {"control.mpc.noise_std", "2.01", "2"},
      {"control.mpc.knot_steps", "0", "1"},
      {"control.mpc.knot_steps", "1001", "1000", kLongHorizon},
      {"control.mpc.knot_steps", "41", "40"},  // <= horizon_steps (40)
      {"control.mpc.replan_steps", "0", "1"},
      {"control.mpc.replan_steps", "1001", "1000", kLongHorizon},
      {"control.mpc.replan_steps", "41", "40"},  // <= horizon_steps (40)
      // control.feasibility
      {"control.feasibility.candidates", "1", "2", kAllElite},
      {"control.feasibility.candidates", "65537", "65536"},
      {"control.feasibility.knots", "1", "2"},
      {"control.feasibility.knots", "100001", "100000"},
      {"control.feasibility.max_iterations", "0", "1"},
      {"control.feasibility.max_iterations", "100001", "100000"},
      {"control.feasibility.elite_fraction", "0", "0.008"},
      {"control.feasibility.elite_fraction", "1.01", "1"},
      {"control.feasibility.elite_fraction", "0.0078", "0.0079"},  // x 256 candidates >= 2
      {"control.feasibility.initial_std", "0", "0.005"},
      {"control.feasibility.initial_std", "2.01", "2"},
      {"control.feasibility.min_std", "0", "0.001"},
      {"control.feasibility.min_std", "0.21", "0.2"},  // <= initial_std (0.2)
  };
  return rows;
}

// "a.b.c" and "v" -> "a { b { c: v } }"
std::string Setting(const std::string& field, const std::string& value) {
  std::vector<std::string> parts;
  std::stringstream ss(field);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  std::string text;
  for (size_t i = 0; i + 1 < parts.size(); ++i) text += parts[i] + " { ";
  text += parts.back() + ": " + value;
  for (size_t i = 0; i + 1 < parts.size(); ++i) text += " }";
  return text;
}

const RunConfig& Base() {
  static const RunConfig base = [] {
    StatusOr<RunConfig> c = LoadRunConfig("configs/default.pbtxt", {"sim", "learn", "dist"});
    EXPECT_TRUE(c.ok()) << c.message();
    if (!c.ok()) return RunConfig();
    // With the control section at its defaults, so that its rows are checked too.
    StatusOr<ControlConfig> control = ControlSection(c.value(), "base");
    EXPECT_TRUE(control.ok()) << control.message();
    RunConfig base = c.value();
    if (control.ok()) *base.mutable_control() = control.value();
    // With a disturbances section as the loader fills one (its rows set a part each).
    base.mutable_sim()->mutable_disturbances()->set_nominal_episode_fraction(0);
    return base;
  }();
  return base;
}

// The base config with `extra`, then `field` = `value`; the validation's verdict.
Status With(const Row& row, const std::string& value) {
  RunConfig c = Base();
  for (const std::string& text : {row.extra, Setting(row.field, value)}) {
    if (!google::protobuf::TextFormat::MergeFromString(text, &c))
      return Status::InvalidArgument("the test's own text does not parse: {}", text);
  }
  return ValidateRunConfig(c, {"sim", "learn", "dist"}, "row");
}

// A check the loader makes: a field's range, or a rule across fields.
struct Check {
  std::string field;
  std::string requirement;
};

std::vector<Check> AllChecks() {
  std::vector<Check> all;
  StatusOr<std::vector<FieldRange>> ranges = RangesUnder(RunConfig::descriptor());
  EXPECT_TRUE(ranges.ok()) << ranges.message();
  if (ranges.ok()) {
    for (const FieldRange& r : ranges.value()) all.push_back({r.field, r.range.Requirement()});
  }
  for (RuleSet (*set)() : {SimRules, LearnRules, DistRules, ControlRules}) {
    const RuleSet r = set();
    for (const Rule& rule : r.rules()) all.push_back({rule.field, rule.requirement});
  }
  return all;
}

// The check whose field and requirement the message names ("row: <field>: <requirement> (got x)").
std::string RuleNamedBy(const std::string& message) {
  for (const Check& r : AllChecks()) {
    if (message.find(": " + r.field + ": " + r.requirement + " (got ") != std::string::npos)
      return r.field + ": " + r.requirement;
  }
  return "";
}

class ConfigRule : public ::testing::TestWithParam<size_t> {};

TEST_P(ConfigRule, RefusesPastTheLimitAndAcceptsAtIt) {
  const Row& row = Rows()[GetParam()];
  SCOPED_TRACE(row.field + " refused " + row.refused + ", accepted " + row.accepted);
  const Status refused = With(row, row.refused);
  ASSERT_FALSE(refused.ok());
  const std::string rule = RuleNamedBy(refused.message());
  EXPECT_EQ(rule.rfind(row.field + ": ", 0), 0u)
      << "refused by another rule than one on the field: " << refused.message();
  const Status accepted = With(row, row.accepted);
  EXPECT_TRUE(accepted.ok()) << accepted.message();
}

INSTANTIATE_TEST_SUITE_P(Table, ConfigRule, ::testing::Range<size_t>(0, Rows().size()),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                           std::string name = Rows()[info.param].field;
                           for (char& ch : name)
                             if (ch == '.') ch = '_';
                           return name + "_" + std::to_string(info.param);
                         });

TEST(ConfigRules, EveryRuleHasARefusingAndAnAcceptingRow) {
  std::set<std::string> refused, accepted;
  for (const Row& row : Rows()) {
    if (Status s = With(row, row.refused); !s.ok()) refused.insert(RuleNamedBy(s.message()));
    if (With(row, row.accepted).ok()) accepted.insert(row.field);
  }
  for (const Check& r : AllChecks()) {
    EXPECT_TRUE(refused.count(r.field + ": " + r.requirement))
        << "no row is refused by the check \"" << r.field << ": " << r.requirement << "\"";
    EXPECT_TRUE(accepted.count(r.field)) << "no row accepts a limit of " << r.field;
  }
}

// A disturbance part that is given must give every field; one that is left out is off.
TEST(ConfigRules, ADisturbancePartThatIsGivenGivesEveryField) {
  RunConfig c = Base();
  ASSERT_TRUE(google::protobuf::TextFormat::MergeFromString(
      "sim { disturbances { gusts { probability: 0.5 } } }", &c));
  const Status s = ValidateRunConfig(c, {"sim", "learn", "dist"}, "row");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("sim.disturbances.gusts.amplitude_m_s: missing"), std::string::npos)
      << s.message();
  RunConfig absent = Base();
  ASSERT_TRUE(google::protobuf::TextFormat::MergeFromString("sim { disturbances { } }", &absent));
  EXPECT_TRUE(ValidateRunConfig(absent, {"sim", "learn", "dist"}, "row").ok());
}

// The base itself is valid, so every refusal above is the row's doing.
TEST(ConfigRules, TheBaseOfTheTableIsValid) {
  EXPECT_TRUE(ValidateRunConfig(Base(), {"sim", "learn", "dist"}, "base").ok());
}

}  // namespace
}  // namespace truav::config
