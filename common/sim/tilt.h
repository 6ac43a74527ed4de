// Tilt schedules of Eq. 12 with docs/model.md's corrections, scaled so that each reaches pi/2 at
// `duration_s` (4 s in the paper, where the printed constants apply exactly), clamped to [0, pi/2].
#pragma once

#include "truav/config.pb.h"

namespace truav::sim {

// Tilt angle i_t (rad) of the front rotors at time t_s since the start of the episode.
// Requires a known schedule (not UNSPECIFIED) and duration_s > 0.
double TiltAngle(config::TiltSchedule schedule, double t_s, double duration_s);

// Parses "linear", "power", "sine", "quadratic"; UNSPECIFIED for anything else.
config::TiltSchedule ParseTiltSchedule(const std::string& name);
const char* TiltScheduleName(config::TiltSchedule schedule);

}  // namespace truav::sim
