#include "common/sim/dynamics.h"

#include <cmath>

#include "common/sim/reward.h"

namespace truav::sim {

std::array<double, 4> QuaternionFromEuler(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

const char* RewardTermName(int term) {
  static const char* kNames[kRewardTerms] = {"survival",    "position",      "forward",
                                             "velocity_yz", "attitude",      "rates",
                                             "action",      "action_change", "position_hold",
                                             "speed_hold",  "attitude_hold", "transition_success"};
  return term >= 0 && term < kRewardTerms ? kNames[term] : "unknown";
}

}  // namespace truav::sim
