#include "common/control/allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/sim/dynamics.h"

namespace truav::control {

Allocation Allocate(const sim::SimParams& p, double tilt_rad, const WrenchRequest& req) {
  const double s = std::sin(tilt_rad), c = std::cos(tilt_rad);
  const double lx = p.lx_m, ly = p.ly_m, k = p.k_m, tm = p.max_thrust_n;
  Allocation out;

  // Roll and yaw: [Mx; Mz] = [a, -ly; b, -k] [D; E].
  const double a = ly * c - k * s, b = -(ly * s + k * c);
  const double det = -a * k + ly * b;
  double d = (-k * req.mx_nm + ly * req.mz_nm) / det;
  double e = (-b * req.mx_nm + a * req.mz_nm) / det;

  // Pitch first: m0 = My / lx = R - c F with F in [0, 2 Tm], R in [0, 2 Tm].
  const double m0_req = req.my_nm / lx;
  const double m0 = std::clamp(m0_req, -2.0 * c * tm, 2.0 * tm);
  out.pitch_limited = m0 != m0_req;

  // Then the largest share lambda of (D, E) that leaves a feasible (F, R):
  //   lambda |D| <= Tm, lambda |E| <= Tm, lambda (|E| + c |D|) <= min(m0 + 2 c Tm, 2 Tm - m0).
  const double ad = std::abs(d), ae = std::abs(e);
  double lambda = 1.0;
  if (ad > tm) lambda = std::min(lambda, tm / ad);
  if (ae > tm) lambda = std::min(lambda, tm / ae);
  const double coupled = ae + c * ad;
  const double room = std::max(0.0, std::min(m0 + 2.0 * c * tm, 2.0 * tm - m0));
  if (coupled > room) lambda = std::min(lambda, room / coupled);
  out.roll_yaw_limited = lambda < 1.0;
  d *= lambda;
  e *= lambda;

  // Last the force: F on [lo, hi] from T1, T2 in [0, Tm] and R = m0 + c F from T3, T4.
  double lo = std::abs(d), hi = 2.0 * tm - std::abs(d);
  if (c > 1e-12) {
    lo = std::max(lo, (std::abs(e) - m0) / c);
    hi = std::min(hi, (2.0 * tm - std::abs(e) - m0) / c);
  }
  if (lo > hi) lo = hi = 0.5 * (lo + hi);  // only by rounding: lambda made the set non-empty
  // Weighted least squares along Fx = s F, Fz = 2 c F + m0.
  const double num = req.w_fx * s * req.fx_n + req.w_fz * 2.0 * c * (req.fz_n - m0);
  const double den = req.w_fx * s * s + req.w_fz * 4.0 * c * c;
  const double f_req = num / den;
  const double f = std::clamp(f_req, lo, hi);
  out.force_limited = f != f_req;
  const double r = m0 + c * f;

  out.thrust_n = {0.5 * (f + d), 0.5 * (f - d), 0.5 * (r + e), 0.5 * (r - e)};
  for (double& t : out.thrust_n) t = std::clamp(t, 0.0, tm);
  const sim::Wrench<double> w =
      sim::RotorWrench(p, s, c, out.thrust_n[0], out.thrust_n[1], out.thrust_n[2], out.thrust_n[3]);
  out.fx_n = w.force_B.x;
  out.fz_n = w.force_B.z;
  out.mx_nm = w.moment_B.x;
  out.my_nm = w.moment_B.y;
  out.mz_nm = w.moment_B.z;
  return out;
}

}  // namespace truav::control
