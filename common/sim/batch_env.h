// Many tilt-rotor environment instances stepped at once over contiguous arrays (struct of arrays,
// kLanes instances per SIMD packet). The environment of the paper: observation Eq. 10, reward
// Eq. 11, action in [-1, 1]^4 mapped to thrust commands (a + 1) / 2 * T_max.
#pragma once

#include <cstdint>
#include <vector>

#include "common/sim/disturbances.h"
#include "common/sim/dynamics.h"
#include "common/sim/observation.h"
#include "common/sim/reward.h"
#include "common/sim/start_pool.h"

namespace truav::sim {

enum class InitialMode {
  kRandom,  // Table 2's ranges (config episode.initial), uniform
  kLevel,   // zero attitude and velocity, (y, z) at the target
};

// The physical state of one instance, for logs, plots and evaluation.
struct Snapshot {
  int step = 0;  // control steps taken in this episode
  double time_s = 0;
  double tilt_rad = 0;
  Eigen::Vector3d position_W, velocity_W, velocity_B, euler_rad, rates_B;
  std::array<double, 4> thrust_n{}, action{};  // actual thrust; last action taken (clipped)
};

// What an instance carries from one step to the next, apart from its episode's disturbances: a
// copy continues the flight on another instance (or another env), e.g. for a model-predictive
// controller's rollouts. The tilt follows from `step` on the receiving instance's schedule.
struct InstanceState {
  State<double> x{};                          // rigid body and motor thrusts (StateIndex)
  int step = 0;                               // control steps taken in this episode
  std::array<double, kActDim> prev_action{};  // last action taken (clipped)
};

// Filled by BatchEnv::Step for every instance, sized num_envs (row-major per instance).
struct StepResult {
  std::vector<double> reward;        // Eq. 11 total
  std::vector<double> reward_terms;  // num_envs x kRewardTerms
  std::vector<uint8_t> terminated;   // crashed / left the bounds / non-finite: no bootstrap
  std::vector<uint8_t> truncated;    // reached step_limit alive: bootstrap from final_obs
  std::vector<double> final_obs;     // num_envs x kObsDim; the last observation where done
};

class BatchEnv {
 public:
  struct Options {
    int num_envs = 1;
    uint64_t seed = 0;
    // When an episode ends, start the next one in the same Step (the next observation is the new
    // episode's first). When false, a finished instance is frozen until Reset.
    bool auto_reset = true;
    InitialMode initial = InitialMode::kRandom;
  };

  BatchEnv(const SimParams& params, const Options& options);

  // Starts episode `episode_id` on instance i. Its initial state is a pure function of
  // (options.seed, episode_id), so the same id gives the same episode on any instance.
  void Reset(int i, uint64_t episode_id);
  // Continues instance i from `s` (taken from instance_state of this env or another with the
  // same step_limit): active again, its episode id and its disturbances' draws and streams
  // unchanged. Requires 0 <= s.step < step_limit.
  void SetInstanceState(int i, const InstanceState& s);
  InstanceState instance_state(int i) const;

  // Instance i starts episode i; later auto-resets continue from num_envs upwards.
  void ResetAll();
  // Training only: from now on auto-resets replay recently failed starts (StartPool, seeded from
  // options.seed). An episode fails when it crashes, or misses sim.success at the end of the
  // transition (episode.max_steps). Options with fraction 0 turn it off.
  void SetHardStarts(const HardStartOptions& options);
  // Training only: later resets draw their initial state from Table 2's ranges times `scale`
  // (in (0, 1]; 1, the default, is Table 2 itself), a curriculum on the start.
  void SetInitialScale(double scale) { initial_scale_ = scale; }
  double initial_scale() const { return initial_scale_; }

  // One control step of every active instance. actions: num_envs x kActDim, row-major; values
  // outside [-1, 1] are clipped. Frozen instances (auto_reset off, finished) are skipped and
  // report reward 0 and no flags.
  void Step(const double* actions, StepResult* out);

  int num_envs() const { return n_; }
  const SimParams& params() const { return p_; }
  // num_envs x kObsDim, row-major: the observation each instance's policy acts on next.
  const double* observations() const { return obs_.data(); }
  bool active(int i) const { return active_[i] != 0; }
  uint64_t episode_id(int i) const { return episode_id_[i]; }
  Snapshot snapshot(int i) const;
  // Full state of instance i (see StateIndex).
  State<double> state(int i) const;
  // What instance i's episode drew (sim.disturbances), and the air velocity it flew in last.
  EpisodeDraw draw(int i) const { return dist_.draw(i); }
  std::array<double, 3> wind_W(int i) const { return dist_.wind_W(i); }
  const Disturbances& disturbances() const { return dist_; }
  // The hard-start pool (options.hard_starts; disabled when its fraction is 0).
  const StartPool& start_pool() const { return pool_; }

 private:
  void StepPacket(int base, const double* actions, StepResult* out);
  void WriteObservation(int i);
  // Index of instance i's tilt table entry k (the table of its schedule).
  size_t TiltAt(int i, size_t k) const { return tilt_offset_[i] + k; }

  SimParams p_;
  Options opt_;
  int n_, cap_;                      // instances, rounded up to whole packets
  std::vector<double> x_;            // kStateSize x cap_, x_[s * cap_ + i]
  std::vector<double> prev_action_;  // kActDim x cap_
  std::vector<int> step_;            // control steps taken, per instance
  std::vector<uint8_t> active_;
  std::vector<uint64_t> episode_id_;
  std::vector<uint8_t> missed_;  // missed sim.success at the transition's end (with a pool)
  uint64_t next_episode_id_ = 0;
  StartPool pool_;
  double initial_scale_ = 1.0;
  std::vector<double> obs_;  // n_ x kObsDim
  // sin, cos and angle of the tilt at every half substep of an episode, index
  // step * 2 * substeps + 2 * j + stage; with random schedules one table per schedule, one after
  // the other, and each instance's offset into them.
  std::vector<double> tilt_sin_, tilt_cos_, tilt_;
  size_t tilt_len_ = 0;
  std::vector<size_t> tilt_offset_;
  Disturbances dist_;
};

}  // namespace truav::sim
