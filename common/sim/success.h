// The success criterion of one episode's last state (config sim.success), bound by bound, for a
// scalar state or a SIMD packet of states: the one definition the evaluation (eval::IsSuccess,
// the failure counts) and REWARD_TRUAV's transition-success term share.
#pragma once

#include "common/sim/dynamics.h"
#include "truav/config.pb.h"

namespace truav::sim {

// 1 where the state misses that bound, else 0. A NaN misses every bound it enters.
template <class T>
struct SuccessMisses {
  T attitude, altitude, lateral, speed;
  T any() const { return Max(Max(attitude, altitude), Max(lateral, speed)); }
};

template <class T>
SuccessMisses<T> MissedSuccessBounds(const config::Success& c, const config::Target& target,
                                     const Vec3<T>& euler, const T& y, const T& z, const T& vx) {
  const T zero = Broadcast(0.0, y), one = Broadcast(1.0, y);
  const double ea = c.euler_max_abs_rad();
  SuccessMisses<T> m;
  m.attitude =
      Max(Max(Select(Abs(euler.x) <= ea, zero, one), Select(Abs(euler.y) <= ea, zero, one)),
          Select(Abs(euler.z) <= ea, zero, one));
  m.altitude = Select(Abs(z - target.z_m()) <= c.z_max_dev_m(), zero, one);
  m.lateral = Select(Abs(y - target.y_m()) <= c.y_max_abs_m(), zero, one);
  m.speed = Select(vx >= c.speed_min_m_s(), zero, one);
  return m;
}

}  // namespace truav::sim
