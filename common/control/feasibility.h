// Whether a start can be flown to success at all: an open-loop search over the whole episode's
// throttle sequence on the simulator itself (the episode exactly as an evaluation flies it,
// disturbances and draws included: BatchEnv is deterministic, so every candidate instance reset
// to the same episode id flies the same episode). The cross-entropy method on residuals at
// `knots` knots spread evenly over the episode (linear in between) around an initial sequence,
// e.g. the one a controller flew. A start is saved when a sequence meets sim.success at the
// episode's last step, checked again by replaying it on a fresh environment. A start that is not
// saved within the budget is not proven impossible; one that is saved is proven flyable.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/sim/batch_env.h"
#include "common/status.h"
#include "truav/config.pb.h"

namespace truav::control {

// The search's options (config control.feasibility, where each is documented).
struct FeasibilityOptions {
  int candidates = 256;
  int knots = 20;
  int max_iterations = 100;
  double elite_fraction = 0.1;
  double initial_std = 0.2;
  double min_std = 0.005;
  uint64_t seed = 0;
};

FeasibilityOptions FeasibilityOptionsFromConfig(const config::Feasibility& f);

// Checks options against the episode length (the ranges are the config rules'): an error naming
// the option and the value.
Status ValidateFeasibilityOptions(const FeasibilityOptions& o, int max_steps);

// How an episode flown open-loop ended, and its margin to each bound of sim.success at its last
// state (positive: inside the bound, in the bound's unit).
struct FlightEnd {
  bool crashed = false;            // terminated before max_steps
  int steps = 0;                   // control steps flown
  sim::Snapshot last;              // the last state
  bool success = false;            // not crashed, max_steps flown, every bound met
  double attitude_margin_rad = 0;  // euler_max_abs - max(|roll|, |pitch|, |yaw|)
  double altitude_margin_m = 0;    // z_max_dev - |z - target z|
  double lateral_margin_m = 0;     // y_max_abs - |y - target y|
  double speed_margin_m_s = 0;     // vx - speed_min
  // The worst bound's use of its room: max over the bounds of |error| / bound (the speed's error
  // is its shortfall below the target speed, over target - speed_min); <= 1 where every bound
  // is met.
  double worst_fraction = 0;
};

FlightEnd MeasureEnd(const sim::SimParams& params, const sim::Snapshot& last, bool crashed);

// Flies `actions` (max_steps x kActDim, row-major) open-loop on a fresh environment from episode
// `episode_id` of (seed, initial) and reports how it ended.
FlightEnd Replay(const sim::SimParams& params, uint64_t seed, sim::InitialMode initial,
                 uint64_t episode_id, const std::vector<double>& actions);

struct FeasibilityResult {
  uint64_t episode_id = 0;
  bool initial_success = false;  // the initial sequence already met the criterion
  bool saved = false;            // a sequence meeting the criterion was found (and replayed)
  FlightEnd best;                // the best sequence's flight (the saving one when saved)
  std::vector<double> actions;   // that sequence, max_steps x kActDim
  int iterations = 0;            // CEM iterations used
  uint64_t rollouts = 0;         // episodes simulated (candidates x iterations + the replay)
};

class FeasibilitySearch {
 public:
  // `params` is copied; the starts are episodes of (seed, initial). Options must be valid.
  FeasibilitySearch(const sim::SimParams& params, uint64_t seed, sim::InitialMode initial,
                    const FeasibilityOptions& options);
  ~FeasibilitySearch();

  // Searches episode `episode_id` around `initial_actions` (max_steps x kActDim). Stops at the
  // first iteration whose best candidate meets the criterion, or after max_iterations.
  FeasibilityResult Search(uint64_t episode_id, const std::vector<double>& initial_actions);

 private:
  // The sequence of residual knots `z` (knots x kActDim) around `base`, clipped to [-1, 1].
  void Sequence(const std::vector<double>& base, const double* z, double* out) const;

  sim::SimParams p_;
  uint64_t seed_;
  sim::InitialMode initial_;
  FeasibilityOptions o_;
  std::unique_ptr<sim::BatchEnv> env_;
};

}  // namespace truav::control
