#include "learner/criterion.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/eval/criterion.h"
#include "common/eval/episode_stats.h"
#include "common/eval/evaluate.h"
#include "common/policy/policy_controller.h"

namespace truav::learner {

CriterionCheck::CriterionCheck(const sim::SimParams& params,
                               const config::StopAtCriterion& criterion)
    : params_(params), criterion_(criterion), stop_(criterion) {
  stop_.set_min_success_rate(std::max(criterion.min_success_rate(), criterion.stop_success_rate()));
}

CriterionResult CriterionCheck::Check(const policy::Policy& policy, int to_beat) const {
  const auto start = std::chrono::steady_clock::now();
  policy::PolicyController controller(policy, "validation");
  eval::EvalOptions o;
  o.episodes = criterion_.episodes();
  o.seed = criterion_.seed();
  o.initial = sim::InitialMode::kRandom;
  o.batch = 256;
  // More failures than this and the success bound cannot hold any more; as many as `to_beat`
  // and the check cannot beat that one either.
  const int allowed_failures =
      static_cast<int>(std::floor((1.0 - stop_.min_success_rate()) * stop_.episodes() + 1e-9));
  o.stop_early = [allowed_failures, to_beat](int done, int successes) {
    const int failures = done - successes;
    return failures > allowed_failures && (to_beat < 0 || failures >= to_beat);
  };
  const std::vector<eval::EpisodeRecord> records =
      eval::RunEpisodes(params_, controller, o, nullptr);

  // The same statistics truav-eval reports (angles in degrees).
  const eval::Summary sum = eval::Summarize(records);
  CriterionResult r;
  r.episodes = sum.episodes();
  r.gave_up_early = r.episodes < criterion_.episodes();
  r.success_rate = sum.success_rate();
  r.failures = static_cast<int>(std::lround((1.0 - r.success_rate) * r.episodes));
  r.mean_abs_final_angle_deg = {sum.final_roll_deg().mean_abs(), sum.final_pitch_deg().mean_abs(),
                                sum.final_yaw_deg().mean_abs()};
  r.mean_final_speed_m_s = sum.final_speed_m_s().mean();
  r.met = !r.gave_up_early && eval::JudgeCriterion(sum, stop_).met();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace truav::learner
