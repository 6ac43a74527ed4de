// The observation of Eq. 10 and the action: their layout and sizes, defined once. The simulator
// writes observations only through WriteObservation; the policy's input and output sizes, the
// DDS messages and the exported flight-software header read kObsDim and kActDim from here.
// Frames and signs: docs/model.md.
#pragma once

#include <array>

#include "common/sim/dynamics.h"

namespace truav::sim {

// Index of each quantity in an observation (SI units; W is the world, B the body frame, FLU).
enum ObsIndex : int {
  kObsY = 0,  // y, position across the track in W (m)
  kObsZ,      // z, altitude in W (m)
  kObsU,      // u, velocity along body x in B (m/s)
  kObsV,      // v, velocity along body y in B (m/s)
  kObsW,      // w, velocity along body z in B (m/s)
  kObsRoll,   // phi, ZYX Euler angles of B in W (rad); pitch is positive nose down
  kObsPitch,  // theta
  kObsYaw,    // psi
  kObsP,      // p, body rates in B (rad/s)
  kObsQ,      // q
  kObsR,      // r
  kObsTilt,   // i_t, tilt of the front rotors (rad): 0 thrust up .. pi/2 thrust forward
  kObsDim     // the size of an observation
};
inline constexpr int kActDim = 4;  // a_1..a_4 in [-1, 1], the throttles of r1..r4

// Lane `lane` of a packet, or the scalar itself.
inline double LaneValue(double v, int /*lane*/) { return v; }
inline double LaneValue(const Packet& v, int lane) { return v[lane]; }

// Writes into obs[kObsDim] the observation of state x (lane `lane` of a packet, ignored for a
// scalar state) whose ZYX Euler angles are euler_rad, at tilt tilt_rad.
template <class T>
void WriteObservation(const State<T>& x, const Vec3<T>& euler_rad, const T& tilt_rad, int lane,
                      double* obs) {
  obs[kObsY] = LaneValue(x[kPy], lane);
  obs[kObsZ] = LaneValue(x[kPz], lane);
  obs[kObsU] = LaneValue(x[kVx], lane);
  obs[kObsV] = LaneValue(x[kVy], lane);
  obs[kObsW] = LaneValue(x[kVz], lane);
  obs[kObsRoll] = LaneValue(euler_rad.x, lane);
  obs[kObsPitch] = LaneValue(euler_rad.y, lane);
  obs[kObsYaw] = LaneValue(euler_rad.z, lane);
  obs[kObsP] = LaneValue(x[kWx], lane);
  obs[kObsQ] = LaneValue(x[kWy], lane);
  obs[kObsR] = LaneValue(x[kWz], lane);
  obs[kObsTilt] = LaneValue(tilt_rad, lane);
}

// The observation of a scalar state at tilt i_t.
inline std::array<double, kObsDim> Observe(const State<double>& x, double tilt_rad) {
  std::array<double, kObsDim> obs;
  WriteObservation(x, EulerFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]), tilt_rad, 0, obs.data());
  return obs;
}

}  // namespace truav::sim
