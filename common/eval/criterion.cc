#include "common/eval/criterion.h"

namespace truav::eval {

CriterionVerdict JudgeCriterion(const Summary& summary, const config::StopAtCriterion& criterion) {
  CriterionVerdict v;
  v.set_min_success_rate(criterion.min_success_rate());
  v.set_max_mean_abs_angle_deg(criterion.max_mean_abs_angle_deg());
  v.set_min_mean_speed_m_s(criterion.min_mean_speed_m_s());
  v.set_max_mean_speed_m_s(criterion.max_mean_speed_m_s());
  const double max_deg = criterion.max_mean_abs_angle_deg();
  const bool angles_ok = summary.final_roll_deg().mean_abs() < max_deg &&
                         summary.final_pitch_deg().mean_abs() < max_deg &&
                         summary.final_yaw_deg().mean_abs() < max_deg;
  const double speed = summary.final_speed_m_s().mean();
  v.set_met(summary.episodes() > 0 &&
            summary.success_rate() >= criterion.min_success_rate() - 1e-12 && angles_ok &&
            speed >= criterion.min_mean_speed_m_s() && speed <= criterion.max_mean_speed_m_s());
  return v;
}

}  // namespace truav::eval
