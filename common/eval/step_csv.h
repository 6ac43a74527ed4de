// The per-step CSV of an evaluation, for plots (deploy/plot_eval.py).
#pragma once

#include <cstdint>
#include <ostream>

#include "common/sim/batch_env.h"

namespace truav::eval {

// The header line (no newline) and its column count. One row per control step: the state after
// the step, the action (clipped, in [-1, 1]) that led there and the step's Eq. 11 reward.
const char* StepCsvHeader();
inline constexpr int kStepCsvColumns = 28;

// Appends one row for episode `episode_id` with state `s` (after the step) and `reward`.
void WriteStepCsvRow(std::ostream& out, uint64_t episode_id, const sim::Snapshot& s, double reward);

}  // namespace truav::eval
