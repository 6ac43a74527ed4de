// Disturbances and model error of sim.disturbances (config.proto): Dryden turbulence, 1 - cosine
// gusts, sensor noise, bias and delay, actuator scatter, a partial motor failure, throttle
// quantisation and per-episode randomisation of the airframe. BatchEnv owns one Disturbances
// and asks it, per packet of lanes, for the model, the wind and the thrust commands, and per
// instance for what the policy observes. With every part off each of these is the nominal one,
// computed as before (tests/common/sim_golden_test.cc).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/random/episode_rng.h"
#include "common/sim/dynamics.h"
#include "common/sim/observation.h"

namespace truav::sim {

// The random streams of an episode (random::EpisodeRng): stream 0 is the initial state; every
// disturbance part draws from a stream of its own.
enum Stream : uint64_t {
  kStreamInitialState = 0,
  kStreamRandomisation = 1,
  kStreamActuators = 2,
  kStreamGusts = 3,
  kStreamSensorBias = 4,
  kStreamTurbulence = 5,   // per step
  kStreamSensorNoise = 6,  // per step
  kStreamNominal = 7,      // whether the episode is a nominal one (nominal_episode_fraction)
};

// The tilt schedules of Eq. 12 in the order of a random schedule's index
// (Randomisation.random_tilt_schedule): Disturbances::tilt_index(i) indexes this table.
inline constexpr std::array<config::TiltSchedule, 4> kRandomTiltSchedules = {
    config::TILT_LINEAR, config::TILT_POWER, config::TILT_SINE, config::TILT_QUADRATIC};

// One Dryden component sampled at the control step: x' = Phi x + L n (n ~ N(0, I)), y = c . x,
// the exact discretisation of the shaping filter, scaled so that var(y) = sigma^2. `p0` is the
// Cholesky factor of the stationary covariance, from which an episode's first state is drawn.
struct DrydenAxis {
  int order = 1;  // 1: u (first-order filter); 2: v and w
  double phi[2][2] = {};
  double l[2][2] = {};
  double p0[2][2] = {};
  double c[2] = {};
  double sigma = 0;     // m/s
  double length_m = 0;  // scale length L
};

struct Dryden {
  double w20_m_s = 0, altitude_m = 0, airspeed_m_s = 0, dt_s = 0;
  DrydenAxis axis[3];  // u, v, w along world x, y, z
};

// The low-altitude Dryden model (MIL-F-8785C / MIL-HDBK-1797) for W20, altitude h and airspeed
// V, sampled every dt.
Dryden MakeDryden(double w20_m_s, double altitude_m, double airspeed_m_s, double dt_s);
// W20 of a turbulence config (the intensity's, or the given wind speed).
double TurbulenceW20(const config::Turbulence& t);
// The one-sided power spectral density (m^2/s^2 per rad/s) of the continuous model, axis 0..2.
double DrydenPsd(const DrydenAxis& a, double airspeed_m_s, double omega_rad_s);
// One step of one axis: advances `x` with two standard normals and returns the new velocity.
double DrydenStep(const DrydenAxis& a, double x[2], double n0, double n1);

// What an episode drew, for logs and tests (nominal values where a part is off).
struct EpisodeDraw {
  double mass_kg = 0;
  std::array<double, 3> inertia_diag_kg_m2{};
  std::array<double, 3> cg_offset_m{};
  double lx_m = 0, ly_m = 0;
  std::array<double, 12> aero{};  // cl0, cl_alpha, cl_q, cd0, cm0, cm_alpha, cm_q, cy_beta,
                                  // cl_beta, cn_beta, cl_p, cn_r
  std::array<double, 4> thrust_gain{}, time_constant_s{};
  int failed_motor = -1;  // -1: none
  int failure_step = 0;
  double failure_efficiency = 1;
  bool gust = false;
  double gust_start_s = 0, gust_duration_s = 0, gust_amplitude_m_s = 0;
  std::array<double, 3> gust_direction{};
  std::array<double, kObsDim> obs_bias{};
  config::TiltSchedule tilt_schedule = config::TILT_SCHEDULE_UNSPECIFIED;
  bool nominal = false;  // drew nothing (Disturbances.nominal_episode_fraction)
};

class Disturbances {
 public:
  // `lanes`: instances rounded up to whole packets.
  Disturbances(const SimParams& p, int lanes);

  bool randomises_model() const { return model_per_lane_; }
  bool random_tilt() const { return random_tilt_; }
  bool changes_commands() const { return commands_; }
  bool changes_observations() const { return observations_; }
  bool moves_air() const { return air_; }

  // Draws episode `episode_id`'s disturbances for lane i.
  void Reset(int i, uint64_t seed, uint64_t episode_id);
  // The hover thrust of lane i (N per motor) and its throttle action, for the episode's start.
  double hover_thrust_n(int i) const;
  double hover_action(int i) const;
  // Which tilt table lane i follows (its index in kRandomTiltSchedules when random_tilt(), else
  // 0).
  int tilt_index(int i) const { return random_tilt_ ? tilt_index_[i] : 0; }

  // The model of the packet at `base`, with the air's velocity for control step step[l] of each
  // lane (turbulence advanced one step for active lanes). Valid until the next call.
  const Model<Packet>& PacketModel(int base, const int* step, const bool* active);
  // Thrust commands (N) for the clipped actions `a` of the packet at `base`.
  void Commands(int base, const int* step, const std::array<Packet, 4>& a,
                std::array<Packet, 4>* cmd) const;
  // Replaces the true observation `obs` of lane i by what its policy sees (delay, bias, noise).
  // Call once per step, after the step (it pushes `obs` into the delay line), and with `first`
  // for an episode's first observation (which fills the delay line).
  void Observe(int i, double* obs, bool first);

  EpisodeDraw draw(int i) const;
  const Dryden& dryden() const { return dryden_; }
  // The air velocity in W (m/s) lane i flew in during its last step.
  std::array<double, 3> wind_W(int i) const;

 private:
  enum Field : int {
    kInvMass,
    kMg,
    kJ,
    kJi = kJ + 9,
    kLx = kJi + 9,
    kLy,
    kInvTau,
    kAero = kInvTau + 4,
    kCg = kAero + 12,
    kGain = kCg + 3,
    kTau = kGain + 4,
    kFields = kTau + 4
  };
  double& at(int field, int i) { return lane_[static_cast<size_t>(field) * lanes_ + i]; }
  // Lane i's per-lane fields as the nominal model has them.
  void SetNominalLane(int i);
  double at(int field, int i) const { return lane_[static_cast<size_t>(field) * lanes_ + i]; }

  SimParams p_;
  config::Disturbances d_;
  int lanes_;
  bool model_per_lane_ = false, random_tilt_ = false, commands_ = false, observations_ = false,
       air_ = false, turbulence_ = false, gusts_ = false, cg_ = false;
  Model<Packet> nominal_, scratch_;
  Dryden dryden_;
  std::vector<double> lane_;  // kFields x lanes
  std::vector<int> tilt_index_;
  int nominal_tilt_index_ = 0;  // sim.episode.tilt_schedule's index when random_tilt_
  // Nominal episodes: their share, and which lanes run one.
  double nominal_fraction_ = 0;
  std::vector<uint8_t> nominal_episode_;
  std::vector<double> mass_;  // drawn take-off mass, for hover
  // Failure and gusts.
  std::vector<int> failed_motor_, failure_step_;
  std::vector<double> failure_eff_;
  std::vector<uint8_t> gust_;
  std::vector<double> gust_start_, gust_duration_, gust_amp_, gust_dir_;  // dir: 3 x lanes
  // Turbulence: filter states (5 per lane) and the per-step streams.
  std::vector<double> turb_;
  std::vector<uint64_t> turb_rng_, noise_rng_;
  std::vector<double> wind_;  // 3 x lanes, the last air velocity
  // Sensors: bias (kObsDim per lane), delay line ((delay + 1) x kObsDim per lane), its head.
  int delay_ = 0;
  std::vector<double> bias_, delay_line_;
  std::vector<int> delay_head_;
};

}  // namespace truav::sim
