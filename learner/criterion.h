// The learner's check of its current policy against a success criterion on a validation set
// (dist.stop_at_criterion): the deterministic policy on episodes from Table 2's random starts of
// a seed of its own, in this process.
#pragma once

#include <array>

#include "common/policy/policy.h"
#include "common/sim/params.h"
#include "truav/dist.pb.h"

namespace truav::learner {

struct CriterionResult {
  bool met = false;
  // Episodes evaluated: fewer than asked when the check gave up early (too many failures).
  int episodes = 0;
  bool gave_up_early = false;
  double success_rate = 0;
  int failures = 0;                                  // episodes that missed sim.success
  std::array<double, 3> mean_abs_final_angle_deg{};  // roll, pitch, yaw
  double mean_final_speed_m_s = 0;
  double seconds = 0;  // wall time of the check
};

class CriterionCheck {
 public:
  // `params`: the evaluation task (episodes of params.step_limit steps, Table 2's starts);
  // `criterion` passed the dist rules. The check applies the stop's success bar,
  // max(min_success_rate, stop_success_rate), with the criterion's angle and speed bounds.
  CriterionCheck(const sim::SimParams& params, const config::StopAtCriterion& criterion);

  // The check gives up as soon as the criterion cannot hold any more and, with `to_beat` >= 0,
  // the policy cannot beat a check that had `to_beat` failures either (a tie does not beat it):
  // a completed check (gave_up_early false) is exact, so the best of them can be kept.
  CriterionResult Check(const policy::Policy& policy, int to_beat = -1) const;

  const config::StopAtCriterion& criterion() const { return criterion_; }

 private:
  sim::SimParams params_;
  config::StopAtCriterion criterion_;
  config::StopAtCriterion stop_;  // criterion_ with the stop's success bar
};

}  // namespace truav::learner
