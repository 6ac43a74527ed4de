// Per-episode measures of an evaluation and their summary over a run (eval.proto).
#pragma once

#include <array>
#include <vector>

#include "common/sim/batch_env.h"
#include "truav/config.pb.h"
#include "truav/eval.pb.h"

namespace truav::eval {

// What one finished episode contributes to a summary. Angles in rad, SI units.
struct EpisodeRecord {
  uint64_t episode_id = 0;
  bool terminated = false;  // crashed or left the bounds before step_limit
  bool success = false;     // under the config's criterion (IsSuccess)
  // Survived step_limit steps but missed this bound of the criterion at the last step.
  bool failed_attitude = false, failed_altitude = false, failed_lateral = false,
       failed_speed = false;
  bool non_finite = false;  // the simulation went non-finite (ended as a crash)
  int length_steps = 0;
  std::array<double, 3> final_euler_rad{};
  std::array<double, 3> final_position_m{};  // world x, y, z at the last step
  double final_speed_m_s = 0;                // world forward speed vx at the last step
  double final_altitude_error_m = 0;         // z - target_z
  double final_lateral_error_m = 0;          // y - target_y
  double rms_attitude_error_rad = 0;         // sqrt(mean over steps of |euler|^2)
  double mean_abs_action = 0;                // mean over steps and motors of |a|
  double mean_action_jitter = 0;             // mean over steps t >= 2 and motors of |a_t - a_{t-1}|
  double mean_throttle = 0;  // mean over steps and motors of the throttle (a + 1) / 2
};

// Success of an episode that ended in state `last`: it was not terminated, reached
// `max_steps`, and at its last step meets every bound of `criterion` around `target`.
bool IsSuccess(const config::Success& criterion, const config::Target& target, int max_steps,
               bool terminated, const sim::Snapshot& last);

// Builds an EpisodeRecord step by step: Add the snapshot after every step, then Finish.
class EpisodeAccumulator {
 public:
  void Clear();
  void Add(const sim::Snapshot& after_step);
  // The record of the episode whose last state was the one added last. At least one Add first.
  EpisodeRecord Finish(uint64_t episode_id, bool terminated, const sim::SimParams& params) const;

 private:
  int steps_ = 0;
  double sum_euler2_ = 0, sum_abs_a_ = 0, sum_jitter_ = 0, sum_throttle_ = 0;
  std::array<double, sim::kActDim> prev_a_{};
  sim::Snapshot last_;
};

// Mean, population std, max |x| and mean |x| of the finite values of xs; all zero when there
// are none.
Stat MakeStat(const std::vector<double>& xs);

// Counts, success rate and statistics of `records` (run metadata is left to the caller).
// Angles are reported in degrees. An empty set gives episodes 0 and success_rate 0.
Summary Summarize(const std::vector<EpisodeRecord>& records);

}  // namespace truav::eval
