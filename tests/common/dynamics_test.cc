// The equations of motion against the paper's equations and MODEL.md's numbers.
#include "common/sim/dynamics.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

using testing::PaperParams;

State<double> Level(double z = 5.0) {
  State<double> x{};
  x[kQw] = 1.0;
  x[kPz] = z;
  return x;
}

// Eq. 4, written out entry by entry.
Eigen::Matrix<double, 6, 4> PaperA(double i, double lx, double ly, double k) {
  const double s = std::sin(i), c = std::cos(i);
  Eigen::Matrix<double, 6, 4> A;
  A << s, s, 0, 0,                                   //
      0, 0, 0, 0,                                    //
      c, c, 1, 1,                                    //
      ly * c - k * s, -ly * c + k * s, -ly, ly,      //
      -lx * c, -lx * c, lx, lx,                      //
      -ly * s - k * c, ly * s + k * c, -k, k;
  return A;
}

TEST(RotorWrench, EveryEntryMatchesEq4AtSeveralTilts) {
  const SimParams p = PaperParams();
  for (double tilt : {0.0, 0.3, kPi / 4, 1.2, kPi / 2}) {
    const Eigen::Matrix<double, 6, 4> A = PaperA(tilt, p.lx_m, p.ly_m, p.k_m);
    for (int j = 0; j < 4; ++j) {
      double t[4] = {0, 0, 0, 0};
      t[j] = 1.0;  // unit thrust on motor j gives column j
      const Wrench<double> w =
          RotorWrench(p, std::sin(tilt), std::cos(tilt), t[0], t[1], t[2], t[3]);
      const double col[6] = {w.force_B.x,  w.force_B.y,  w.force_B.z,
                             w.moment_B.x, w.moment_B.y, w.moment_B.z};
      for (int r = 0; r < 6; ++r) {
        EXPECT_NEAR(col[r], A(r, j), 1e-15) << "row " << r << " col " << j << " tilt " << tilt;
      }
    }
  }
}

TEST(Derivative, HoverWithEachMotorAtQuarterWeightIsAtRest) {
  const SimParams p = PaperParams();
  const double t = p.mass_kg * p.gravity_m_s2 / 4;
  State<double> x = Level();
  for (int m = 0; m < 4; ++m) x[kT1 + m] = t;
  const State<double> d = Derivative<double>(p, x, {t, t, t, t}, 0.0, 1.0);
  for (int k = 0; k < kStateSize; ++k) EXPECT_NEAR(d[k], 0.0, 1e-12) << "index " << k;
}

TEST(Derivative, FreeFallAccelerationIsG) {
  const SimParams p = PaperParams();
  const State<double> d = Derivative<double>(p, Level(), {0, 0, 0, 0}, 0.0, 1.0);
  EXPECT_NEAR(d[kVz], -p.gravity_m_s2, 1e-12);
  EXPECT_NEAR(d[kVx], 0.0, 1e-12);
  EXPECT_NEAR(d[kWy], 0.0, 1e-12);
}

TEST(Derivative, FrontThrustUpPitchesTheNoseUp) {
  const SimParams p = PaperParams();
  State<double> x = Level();
  const double t = p.mass_kg * p.gravity_m_s2 / 4;
  const std::array<double, 4> cmd = {1.2 * t, 1.2 * t, t, t};
  for (int m = 0; m < 4; ++m) x[kT1 + m] = cmd[m];
  // Integrate 0.1 s: positive pitch is nose down, so nose up is pitch < 0.
  StageTilt<double> tilt{{0, 0, 0}, {1, 1, 1}};
  for (int k = 0; k < 10; ++k) Rk4Step(p, x, cmd, 0.01, tilt);
  const Vec3<double> e = EulerFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
  EXPECT_LT(e.y, -1e-3);
  EXPECT_NEAR(e.x, 0.0, 1e-9);
  EXPECT_NEAR(e.z, 0.0, 1e-9);
}

TEST(AeroWrench, LiftActsUpAtPositiveAngleOfAttack) {
  const SimParams p = PaperParams();
  // Body alpha 3 deg: the air comes from below, i.e. the body moves along -z_B (FLU w < 0).
  const double a = 3.0 * kPi / 180, V = 10;
  const Wrench<double> w = AeroWrench<double>(p, V * std::cos(a), 0.0, -V * std::sin(a), 0, 0, 0);
  const Wrench<double> w0 = AeroWrench<double>(p, V, 0.0, 0.0, 0, 0, 0);
  EXPECT_GT(w.force_B.z, w0.force_B.z);
  EXPECT_GT(w0.force_B.z, 0.0);
}

TEST(AeroWrench, PitchStiffnessRestores) {
  // More alpha must give a more nose-down moment (FLU: M_y > 0 is nose down).
  const SimParams p = PaperParams();
  const double V = 10;
  double prev = -1e9;
  for (double a : {-0.1, -0.05, 0.0, 0.05, 0.1}) {
    const Wrench<double> w =
        AeroWrench<double>(p, V * std::cos(a), 0.0, -V * std::sin(a), 0, 0, 0);
    EXPECT_GT(w.moment_B.y, prev) << "alpha " << a;
    prev = w.moment_B.y;
  }
}

TEST(AeroWrench, LevelCruiseAt10MetresPerSecondMatchesModelTrim) {
  // MODEL.md: Q S = 30.6 N; wing alpha 6 deg gives CL = 0.57, lift 17.4 N = 0.89 W, Cm about 0,
  // drag about 1.6 N.
  const SimParams p = PaperParams();
  const Wrench<double> w = AeroWrench<double>(p, 10.0, 0.0, 0.0, 0, 0, 0);
  const double weight = p.mass_kg * p.gravity_m_s2;
  EXPECT_NEAR(w.force_B.z, 17.4, 0.05);
  EXPECT_NEAR(w.force_B.z / weight, 0.89, 0.005);
  EXPECT_NEAR(-w.force_B.x, 1.6, 0.05);
  const double qsc = 30.625 * p.aero.wing_chord_m();
  EXPECT_NEAR(w.moment_B.y / qsc, 0.0, 1e-3);  // Cm
  EXPECT_NEAR(w.force_B.y, 0.0, 1e-12);
  EXPECT_NEAR(w.moment_B.x, 0.0, 1e-12);
  EXPECT_NEAR(w.moment_B.z, 0.0, 1e-12);
}

TEST(AeroWrench, StallCapsLiftNearFourteenDegrees) {
  // MODEL.md: CL_max about 1.07 at 14 deg (wing alpha), stall speed 7.7 m/s.
  const SimParams p = PaperParams();
  const double V = 10, qs = 0.5 * 1.225 * V * V * p.aero.wing_area_m2();
  double best_cl = 0, best_alpha = 0;
  for (double aw = 0.0; aw < 0.5; aw += 0.001) {
    const double a = aw - p.aero.wing_incidence_rad();
    const Wrench<double> w =
        AeroWrench<double>(p, V * std::cos(a), 0.0, -V * std::sin(a), 0, 0, 0);
    // Lift is perpendicular to the air velocity: project the body force onto it.
    const double lift = w.force_B.z * std::cos(a) + w.force_B.x * std::sin(a);
    if (lift / qs > best_cl) best_cl = lift / qs, best_alpha = aw;
  }
  EXPECT_NEAR(best_cl, 1.07, 0.05);
  EXPECT_NEAR(best_alpha * 180 / kPi, 14.0, 1.5);
  const double weight = p.mass_kg * p.gravity_m_s2;
  const double stall_speed = std::sqrt(2 * weight / (1.225 * p.aero.wing_area_m2() * best_cl));
  EXPECT_NEAR(stall_speed, 7.7, 0.2);
}

TEST(AeroWrench, DampingStaysFiniteAsAirspeedVanishes) {
  const SimParams p = PaperParams();
  for (double V : {1e-3, 1e-9, 0.0}) {
    const Wrench<double> w = AeroWrench<double>(p, V, 0.0, 0.0, 3.0, -2.0, 1.0);
    for (double f : {w.force_B.x, w.force_B.y, w.force_B.z, w.moment_B.x, w.moment_B.y,
                     w.moment_B.z}) {
      EXPECT_TRUE(std::isfinite(f));
      EXPECT_LT(std::abs(f), 1e-2);
    }
  }
}

TEST(AeroWrench, RollDampingOpposesRollRate) {
  const SimParams p = PaperParams();
  const Wrench<double> w = AeroWrench<double>(p, 10.0, 0.0, 0.0, 1.0, 0.0, 0.0);
  EXPECT_LT(w.moment_B.x, 0.0);
  const Wrench<double> wq = AeroWrench<double>(p, 10.0, 0.0, 0.0, 0.0, 1.0, 0.0);
  EXPECT_LT(wq.moment_B.y, AeroWrench<double>(p, 10.0, 0.0, 0.0, 0, 0, 0).moment_B.y);
}

TEST(Atan2, MatchesLibmEverywhere) {
  for (double y = -3; y <= 3; y += 0.37) {
    for (double x = -3; x <= 3; x += 0.29) {
      EXPECT_NEAR(Atan2(y, x), std::atan2(y, x), 2e-13) << y << " " << x;
    }
  }
  EXPECT_EQ(Atan2(0.0, 0.0), 0.0);
  Packet y = Packet::LinSpaced(-2, 2), x = Packet::Constant(-0.5);
  Packet r = Atan2(y, x);
  for (int l = 0; l < kLanes; ++l) EXPECT_NEAR(r[l], std::atan2(y[l], x[l]), 2e-13);
}

TEST(Euler, RoundTripsThroughQuaternion) {
  for (double roll : {-0.5, 0.0, 0.4}) {
    for (double pitch : {-1.0, 0.2, 0.5}) {
      for (double yaw : {-2.0, 0.0, 3.0}) {
        const auto q = QuaternionFromEuler(roll, pitch, yaw);
        const Vec3<double> e = EulerFromQuaternion(q[0], q[1], q[2], q[3]);
        EXPECT_NEAR(e.x, roll, 1e-12);
        EXPECT_NEAR(e.y, pitch, 1e-12);
        EXPECT_NEAR(e.z, yaw, 1e-12);
      }
    }
  }
  // Positive pitch is nose down: the body x axis points below the horizon.
  const auto q = QuaternionFromEuler(0, 0.3, 0);
  const Rotation<double> R = RotationFromQuaternion(q[0], q[1], q[2], q[3]);
  EXPECT_LT(R.r20, 0.0);
}

// R_WB of MODEL.md's ZYX convention, R = Rz(yaw) Ry(pitch) Rx(roll), written out by hand (not
// through the code under test): single rotations by 90 deg, a yaw-then-pitch pair that an XYZ
// order would get wrong, and a general case against the closed form.
TEST(Euler, RotationMatchesTheZyxConventionWrittenOut) {
  auto R_of = [](double roll, double pitch, double yaw) {
    const auto q = QuaternionFromEuler(roll, pitch, yaw);
    return RotationFromQuaternion(q[0], q[1], q[2], q[3]);
  };
  auto expect = [](const Rotation<double>& R, const std::array<double, 9>& m, const char* what) {
    const std::array<double, 9> got = {R.r00, R.r01, R.r02, R.r10, R.r11, R.r12,
                                       R.r20, R.r21, R.r22};
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(got[i], m[i], 1e-12) << what << " entry " << i;
  };
  const double h = std::numbers::pi / 2;
  // Roll +90: body y (left) points up.
  expect(R_of(h, 0, 0), {1, 0, 0, 0, 0, -1, 0, 1, 0}, "roll 90");
  // Pitch +90: body x (nose) points down; nose-down is positive pitch.
  expect(R_of(0, h, 0), {0, 0, 1, 0, 1, 0, -1, 0, 0}, "pitch 90");
  // Yaw +90: the nose points to world +y (left).
  expect(R_of(0, 0, h), {0, -1, 0, 1, 0, 0, 0, 0, 1}, "yaw 90");
  // Yaw 90 then pitch 90 about the new y: Rz Ry. (Rx Ry Rz would give {0,0,1, 1,0,0, 0,1,0}.)
  expect(R_of(0, h, h), {0, -1, 0, 0, 0, 1, -1, 0, 0}, "yaw 90, pitch 90");
  const double phi = 0.5, theta = 0.35, psi = 0.7;
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta),
               cp = std::cos(psi), sp = std::sin(psi);
  expect(R_of(phi, theta, psi),
         {cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
          sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
          -st, ct * sf, ct * cf},
         "roll 0.5, pitch 0.35, yaw 0.7");
  // And the angles read back from that rotation's quaternion.
  const auto q = QuaternionFromEuler(phi, theta, psi);
  const Vec3<double> e = EulerFromQuaternion(q[0], q[1], q[2], q[3]);
  EXPECT_NEAR(e.x, phi, 1e-12);
  EXPECT_NEAR(e.y, theta, 1e-12);
  EXPECT_NEAR(e.z, psi, 1e-12);
}

}  // namespace
}  // namespace truav::sim
