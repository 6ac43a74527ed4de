#include "common/control/allocation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/config/load.h"
#include "common/sim/dynamics.h"
#include "tests/common/test_util.h"

namespace truav::control {
namespace {

using ::truav::testing::kDeg;
using ::truav::testing::PaperParams;

WrenchRequest RequestOf(const sim::SimParams& p, double tilt, const std::array<double, 4>& t) {
  const auto w = sim::RotorWrench(p, std::sin(tilt), std::cos(tilt), t[0], t[1], t[2], t[3]);
  WrenchRequest r;
  r.fx_n = w.force_B.x;
  r.fz_n = w.force_B.z;
  r.mx_nm = w.moment_B.x;
  r.my_nm = w.moment_B.y;
  r.mz_nm = w.moment_B.z;
  return r;
}

TEST(AllocationTest, ReproducesFeasibleWrenchExactly) {
  const sim::SimParams p = PaperParams();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> thrust(0.0, p.max_thrust_n);
  for (double tilt_deg : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 89.0, 90.0}) {
    for (int trial = 0; trial < 50; ++trial) {
      const std::array<double, 4> t = {thrust(rng), thrust(rng), thrust(rng), thrust(rng)};
      WrenchRequest req = RequestOf(p, tilt_deg * kDeg, t);
      req.w_fx = 0.3;  // any positive weights: a consistent request has a zero residual
      const Allocation a = Allocate(p, tilt_deg * kDeg, req);
      EXPECT_FALSE(a.pitch_limited || a.roll_yaw_limited || a.force_limited) << tilt_deg;
      for (int m = 0; m < 4; ++m) {
        // At exactly 90 deg, F and R decouple from Fz only through R: still unique.
        EXPECT_NEAR(a.thrust_n[m], t[m], 1e-9) << "tilt " << tilt_deg << " motor " << m;
      }
      EXPECT_NEAR(a.fx_n, req.fx_n, 1e-9);
      EXPECT_NEAR(a.fz_n, req.fz_n, 1e-9);
      EXPECT_NEAR(a.mx_nm, req.mx_nm, 1e-9);
      EXPECT_NEAR(a.my_nm, req.my_nm, 1e-9);
      EXPECT_NEAR(a.mz_nm, req.mz_nm, 1e-9);
    }
  }
}

TEST(AllocationTest, KeepsMomentsWhenForceSaturates) {
  const sim::SimParams p = PaperParams();
  const double tilt = 45.0 * kDeg;
  WrenchRequest req;
  req.fx_n = 30.0;  // far beyond what four motors give
  req.fz_n = 30.0;
  req.mx_nm = 0.2;
  req.my_nm = -0.3;
  req.mz_nm = 0.1;
  const Allocation a = Allocate(p, tilt, req);
  EXPECT_TRUE(a.force_limited);
  EXPECT_FALSE(a.pitch_limited);
  EXPECT_FALSE(a.roll_yaw_limited);
  EXPECT_NEAR(a.mx_nm, req.mx_nm, 1e-9);
  EXPECT_NEAR(a.my_nm, req.my_nm, 1e-9);
  EXPECT_NEAR(a.mz_nm, req.mz_nm, 1e-9);
  EXPECT_LT(a.fz_n, req.fz_n);
  EXPECT_LT(a.fx_n, req.fx_n);
  double max_t = 0;
  for (double t : a.thrust_n) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, p.max_thrust_n);
    max_t = std::max(max_t, t);
  }
  EXPECT_NEAR(max_t, p.max_thrust_n, 1e-9);  // it used the motors to the limit
}

TEST(AllocationTest, PitchBeforeRollAndYaw) {
  const sim::SimParams p = PaperParams();
  const double tilt = 30.0 * kDeg;
  WrenchRequest req;
  req.fz_n = 15.0;
  req.my_nm = -0.8;  // feasible alone
  req.mx_nm = 2.0;   // roll beyond what remains
  req.mz_nm = 0.0;
  const Allocation a = Allocate(p, tilt, req);
  EXPECT_FALSE(a.pitch_limited);
  EXPECT_TRUE(a.roll_yaw_limited);
  EXPECT_NEAR(a.my_nm, req.my_nm, 1e-9);
  EXPECT_GT(a.mx_nm, 0.1);  // as much roll as is left, same sign
  EXPECT_LT(a.mx_nm, req.mx_nm);
  for (double t : a.thrust_n) {
    EXPECT_GE(t, -1e-12);
    EXPECT_LE(t, p.max_thrust_n + 1e-12);
  }
}

TEST(AllocationTest, NoseUpPitchAtFullTiltIsClippedToZero) {
  // At 90 deg the front pair gives no pitch moment and the rear only nose-down (My >= 0).
  const sim::SimParams p = PaperParams();
  WrenchRequest req;
  req.fx_n = 3.0;
  req.my_nm = -0.5;
  const Allocation a = Allocate(p, 90.0 * kDeg, req);
  EXPECT_TRUE(a.pitch_limited);
  EXPECT_NEAR(a.my_nm, 0.0, 1e-9);
  EXPECT_NEAR(a.fx_n, 3.0, 1e-9);  // the forward force is still delivered
}

}  // namespace
}  // namespace truav::control
