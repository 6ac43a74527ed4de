// Control allocation through A(i_t) (paper Eq. 4) with attitude priority.
//
// With F = T1 + T2, D = T1 - T2, R = T3 + T4, E = T3 - T4 (r1 front-left, r2 front-right,
// r3 rear-right, r4 rear-left) and s, c = sin, cos of the tilt, Eq. 4 reads
//   Fx = s F                    Mx = (ly c - k s) D - ly E
//   Fz = c F + R                My = lx (R - c F)
//                               Mz = -(ly s + k c) D - k E
// (Fy = 0). (D, E) give roll and yaw through an invertible 2x2 block (its determinant
// -2 k ly c + (k^2 - ly^2) s never vanishes on [0, pi/2]); My fixes R - c F; what remains is one
// scalar, F, that sets the force in the body x-z plane along the line Fx = s F, Fz = 2 c F + My/lx.
//
// Priority when the motors cannot give all (docs/model.md): pitch moment first, then roll and
// yaw (scaled together, keeping their ratio), and F last, chosen by weighted least squares of the
// (Fx, Fz) request and clipped to the interval the motor limits leave. So saturation gives up
// forward force and collective thrust, never the moments, while moments are feasible at all.
#pragma once

#include <array>

#include "common/sim/params.h"

namespace truav::control {

// A wrench request in the body frame B (FLU). Forces in N, moments in N m, about the CoM.
struct WrenchRequest {
  double fx_n = 0, fz_n = 0;
  double mx_nm = 0, my_nm = 0, mz_nm = 0;
  // Weights of the force errors in the choice of F: the force actually delivered minimises
  // w_fx (Fx - fx)^2 + w_fz (Fz - fz)^2 along the achievable line. Both must be > 0.
  double w_fx = 1, w_fz = 1;
};

struct Allocation {
  std::array<double, 4> thrust_n{};  // r1..r4, each in [0, T_max]
  // What those thrusts produce (A(i_t) T): fx, fz, mx, my, mz.
  double fx_n = 0, fz_n = 0, mx_nm = 0, my_nm = 0, mz_nm = 0;
  bool pitch_limited = false;     // My had to be clipped
  bool roll_yaw_limited = false;  // (Mx, Mz) had to be scaled down
  bool force_limited = false;     // F was clipped to the motor limits
};

// Thrusts for `request` at tilt angle `tilt_rad` in [0, pi/2], each motor within
// [0, params.max_thrust_n]. A request that some thrusts in the box produce exactly (a feasible
// wrench, with fx, fz consistent with Eq. 4) is reproduced exactly. Pure function, thread-safe.
Allocation Allocate(const sim::SimParams& params, double tilt_rad, const WrenchRequest& request);

}  // namespace truav::control
