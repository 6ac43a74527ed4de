#include "common/sim/tilt.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/sim/simd.h"

namespace truav::sim {

double TiltAngle(config::TiltSchedule schedule, double t_s, double duration_s) {
  // Eq. 12 is written for a 4 s transition; s = 4 t / duration maps other durations onto it.
  const double s = std::clamp(t_s, 0.0, duration_s) * 4.0 / duration_s;
  double i = 0.0;
  switch (schedule) {
    case config::TILT_LINEAR:
      i = 0.125 * kPi * s;  // Eq. 12 prints 0.125 pi / t
      break;
    case config::TILT_POWER:
      i = 0.1984 * std::pow(s, 1.5);  // Eq. 12 prints t^(2/3); 0.1984 * 4^1.5 = 1.5872
      break;
    case config::TILT_SINE:
      i = 0.5 * kPi * std::sin(0.125 * kPi * s);
      break;
    case config::TILT_QUADRATIC:
      i = 0.03125 * kPi * s * s;
      break;
    default:
      i = 0.0;
  }
  return std::clamp(i, 0.0, kPi / 2);
}

config::TiltSchedule ParseTiltSchedule(const std::string& name) {
  if (name == "linear") return config::TILT_LINEAR;
  if (name == "power") return config::TILT_POWER;
  if (name == "sine") return config::TILT_SINE;
  if (name == "quadratic") return config::TILT_QUADRATIC;
  return config::TILT_SCHEDULE_UNSPECIFIED;
}

const char* TiltScheduleName(config::TiltSchedule schedule) {
  switch (schedule) {
    case config::TILT_LINEAR:
      return "linear";
    case config::TILT_POWER:
      return "power";
    case config::TILT_SINE:
      return "sine";
    case config::TILT_QUADRATIC:
      return "quadratic";
    default:
      return "unspecified";
  }
}

}  // namespace truav::sim
