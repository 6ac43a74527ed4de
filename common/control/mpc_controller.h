// Sampling-based model-predictive control (MPPI, Williams et al. 2017) with truav's own batched
// simulator as its model. Every `replan_steps` control steps it copies the instance's state onto
// `samples` instances of a nominal BatchEnv (the config's simulator, its steady wind included,
// without sim.disturbances: it never sees an episode's turbulence, gusts, draws or noise), rolls
// out as many throttle sequences of `horizon_steps` from there (the current plan plus Gaussian
// noise at knots `knot_steps` apart, linear in between), and moves the plan to the
// exponentially weighted mean of the candidates, `iterations` times. It then flies the plan's
// first steps; the next plan starts from the old one shifted by the steps flown (warm start).
//
// The cost (MpcCost) is the success criterion's (sim.success), each error over a scale and
// squared: at every step the attitude (over a looser scale than the bound), the altitude and
// lateral errors 1 s ahead at the current velocity, the forward-speed shortfall below a steady
// ramp to the target speed, and a small rate term; at the horizon's last step that running cost
// again, weighted; at the episode's last step (max_steps, where an evaluation judges success) the
// errors in units of the bounds, weighted heavily, plus a fixed penalty for each bound missed; a
// crash costs more than any flight. Near the end the horizon shrinks to the steps left. The
// constants, and how they were chosen, are in mpc_controller.cc and docs/mpc.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/control/controller.h"
#include "truav/config.pb.h"

namespace truav::control {

// The planner's options (config control.mpc, where each is documented; the defaults there).
struct MpcOptions {
  int samples = 256;         // candidate sequences per iteration (>= 2)
  int horizon_steps = 40;    // control steps looked ahead (>= 1)
  int iterations = 1;        // MPPI updates per re-plan (>= 1)
  double temperature = 0.1;  // in units of the candidates' cost spread (median - min); > 0
  double noise_std = 0.15;   // throttle action noise at the knots (action units, [-1, 1])
  int knot_steps = 4;        // control steps between noise knots (>= 1)
  int replan_steps = 1;      // control steps flown per plan (>= 1, <= horizon_steps)
  uint64_t seed = 0;         // of the sampling noise (with the episode id and step)
};

// The options of a validated config's control.mpc section.
MpcOptions MpcOptionsFromConfig(const config::Mpc& mpc);

// The cost of a flight, in units of the success bounds (see the file comment). Pure functions of
// the state; `step` is the control step count after the step.
class MpcCost {
 public:
  explicit MpcCost(const sim::SimParams& params);
  // The running cost of the state instance i of `env` is in after a step, `step` steps into
  // the episode.
  double Running(const sim::BatchEnv& env, int i, int step) const;
  // The cost of ending the episode (max_steps reached) in that state.
  double EpisodeEnd(const sim::BatchEnv& env, int i) const;
  // The cost of a crash with `steps_left` of the episode unflown.
  double Crash(int steps_left) const;

 private:
  struct Errors {
    // Squared, in units of the success bounds, for the episode's end.
    double attitude_end, altitude_end, lateral_end, speed_end;
    // Squared, scaled for the running cost (see mpc_controller.cc).
    double attitude, altitude, lateral, speed, rates;
    int missed;  // success bounds missed
  };
  Errors Measure(const sim::BatchEnv& env, int i, int step) const;
  sim::SimParams p_;
};

class MpcController final : public Controller {
 public:
  // `params` is copied with its disturbances removed (the nominal model). num_envs must equal
  // the num_envs of the env passed to Act. `options` must be valid (ValidateMpcOptions).
  MpcController(const sim::SimParams& params, const MpcOptions& options, int num_envs);
  ~MpcController() override;

  std::string name() const override { return "mpc"; }
  void Reset(int i) override;
  void Act(const sim::BatchEnv& env, double* actions) override;

  // Plans from `start` for instance i (episode `episode_id`) and returns the action to take now.
  // Advances the instance's plan by one step.
  std::array<double, sim::kActDim> ActOne(int i, uint64_t episode_id,
                                          const sim::InstanceState& start);

  // Control steps rolled out so far, over all instances (for cost reports).
  uint64_t rollout_steps() const { return rollout_steps_; }

 private:
  void Plan(int i, uint64_t episode_id, const sim::InstanceState& start);

  sim::SimParams p_;
  MpcOptions o_;
  MpcCost cost_;
  std::unique_ptr<sim::BatchEnv> model_;  // samples instances of the nominal model
  // Per instance: the plan (horizon_steps x kActDim), and the steps flown since it was made
  // (-1: no plan yet).
  std::vector<std::vector<double>> plan_;
  std::vector<int> flown_;
  // Scratch of one planning: candidates' actions (samples x horizon x kActDim), costs, weights.
  std::vector<double> candidates_, cost_sum_, weights_, step_actions_, knots_;
  sim::StepResult result_;
  std::vector<uint8_t> was_active_;
  uint64_t rollout_steps_ = 0;
};

}  // namespace truav::control
