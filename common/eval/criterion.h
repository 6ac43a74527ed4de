// The run's success criterion (dist.stop_at_criterion) judged on the summary of an evaluation:
// the one definition the learner's validation check and truav-eval's summary.json share, and
// that the scripts read from summary.json instead of judging again.
#pragma once

#include "truav/dist.pb.h"
#include "truav/eval.pb.h"

namespace truav::eval {

// The verdict on `summary` under `criterion`: met when there was at least one episode, the
// success rate is >= min_success_rate (within 1e-12, a rate printed and read back), each mean
// |final angle| is < max_mean_abs_angle_deg and the mean final speed is within
// [min_mean_speed_m_s, max_mean_speed_m_s]. A NaN statistic meets no bound. The verdict carries
// the bar it was judged by.
CriterionVerdict JudgeCriterion(const Summary& summary, const config::StopAtCriterion& criterion);

}  // namespace truav::eval
