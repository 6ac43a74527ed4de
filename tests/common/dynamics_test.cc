// The equations of motion against the paper's equations and docs/model.md's numbers.
#include "common/sim/dynamics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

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
  A << s, s, 0, 0,                               //
      0, 0, 0, 0,                                //
      c, c, 1, 1,                                //
      ly * c - k * s, -ly * c + k * s, -ly, ly,  //
      -lx * c, -lx * c, lx, lx,                  //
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
    const Wrench<double> w = AeroWrench<double>(p, V * std::cos(a), 0.0, -V * std::sin(a), 0, 0, 0);
    EXPECT_GT(w.moment_B.y, prev) << "alpha " << a;
    prev = w.moment_B.y;
  }
}

TEST(AeroWrench, LevelCruiseAt10MetresPerSecondMatchesModelTrim) {
  // docs/model.md: Q S = 30.6 N; wing alpha 6 deg gives CL = 0.57, lift 17.4 N = 0.89 W, Cm ~0,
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
  // docs/model.md: CL_max about 1.07 at 14 deg (wing alpha), stall speed 7.7 m/s.
  const SimParams p = PaperParams();
  const double V = 10, qs = 0.5 * 1.225 * V * V * p.aero.wing_area_m2();
  double best_cl = 0, best_alpha = 0;
  for (double aw = 0.0; aw < 0.5; aw += 0.001) {
    const double a = aw - p.aero.wing_incidence_rad();
    const Wrench<double> w = AeroWrench<double>(p, V * std::cos(a), 0.0, -V * std::sin(a), 0, 0, 0);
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
    for (double f :
         {w.force_B.x, w.force_B.y, w.force_B.z, w.moment_B.x, w.moment_B.y, w.moment_B.z}) {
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

// The motor lag T' = (cmd - T) / tau with docs/model.md's tau = 0.033 s: a command step gives
// T(t) = cmd (1 - exp(-t / tau)), as the integrator steps it (RK4 at the control substep).
TEST(MotorLag, StepResponseIsFirstOrderWithTheModelsTimeConstant) {
  const SimParams p = PaperParams();
  ASSERT_DOUBLE_EQ(p.motor_tau_s, 0.033);
  const double cmd = 3.0, h = 0.02 / 3;
  State<double> x = Level(100.0);  // high up: nothing else ends the run
  for (int m = 0; m < 4; ++m) x[kT1 + m] = 0.0;
  const std::array<double, 4> c = {cmd, cmd, cmd, cmd};
  const StageTilt<double> tilt{{0, 0, 0}, {1, 1, 1}};
  double worst = 0;
  for (int k = 1; k <= 30; ++k) {  // 0.2 s, six time constants
    Rk4Step(p, x, c, h, tilt);
    const double expected = cmd * (1.0 - std::exp(-k * h / 0.033));
    for (int m = 0; m < 4; ++m) worst = std::max(worst, std::abs(x[kT1 + m] - expected));
  }
  // RK4's global error for h / tau = 0.2 is about 1e-5 of the step; a wrong tau (even 0.030
  // or 0.036) or an Euler step would miss by more than 1e-2.
  EXPECT_LT(worst, 1e-4 * cmd);
  // One time constant: 63.2 % of the step.
  State<double> y = Level(100.0);
  for (int m = 0; m < 4; ++m) y[kT1 + m] = 0.0;
  const double h_tau = 0.033 / 10;
  for (int k = 0; k < 10; ++k) Rk4Step(p, y, c, h_tau, tilt);
  EXPECT_NEAR(y[kT1] / cmd, 1.0 - std::exp(-1.0), 1e-6);
}

// The aerodynamics see the velocity relative to the air, v_B - R^T wind_W; gravity, rotors and
// the kinematics (p_W' = R v_B) see the ground velocity.
TEST(Wind, AerodynamicsSeeTheAirRelativeVelocity) {
  SimParams calm = PaperParams();
  calm.wind_W_m_s = Eigen::Vector3d::Zero();
  SimParams windy = calm;
  // Yawed 90 deg (nose along world +y) in a 10 m/s wind blowing towards world -y: a headwind.
  windy.wind_W_m_s = Eigen::Vector3d(0, -10, 0);
  const auto q = QuaternionFromEuler(0.05, -0.08, std::numbers::pi / 2);
  State<double> still = Level(), flying = Level();
  for (State<double>* s : {&still, &flying}) {
    (*s)[kQw] = q[0], (*s)[kQx] = q[1], (*s)[kQy] = q[2], (*s)[kQz] = q[3];
    (*s)[kWx] = 0.1, (*s)[kWy] = -0.2, (*s)[kWz] = 0.05;
    for (int m = 0; m < 4; ++m) (*s)[kT1 + m] = 4.0;
  }
  // At rest over the ground in the wind, the air-relative velocity in B is -R^T wind_W.
  const Rotation<double> R = RotationFromQuaternion(q[0], q[1], q[2], q[3]);
  const Eigen::Vector3d w = windy.wind_W_m_s;
  flying[kVx] = -(R.r00 * w.x() + R.r10 * w.y() + R.r20 * w.z());
  flying[kVy] = -(R.r01 * w.x() + R.r11 * w.y() + R.r21 * w.z());
  flying[kVz] = -(R.r02 * w.x() + R.r12 * w.y() + R.r22 * w.z());
  EXPECT_GT(flying[kVx], 9.9);                          // nearly all along the nose
  const double st = std::sin(0.3), ct = std::cos(0.3);  // some tilt
  const Wrench<double> a = TotalWrench(windy, still, R, st, ct);
  const Wrench<double> b = TotalWrench(calm, flying, R, st, ct);
  for (auto [x, y] : {std::pair{a.force_B.x, b.force_B.x},
                      {a.force_B.y, b.force_B.y},
                      {a.force_B.z, b.force_B.z},
                      {a.moment_B.x, b.moment_B.x},
                      {a.moment_B.y, b.moment_B.y},
                      {a.moment_B.z, b.moment_B.z}}) {
    EXPECT_NEAR(x, y, 1e-12);
  }
  // The headwind makes lift: the wing sees 10 m/s although the vehicle stands still.
  const Wrench<double> none = TotalWrench(calm, still, R, st, ct);
  EXPECT_GT(a.force_B.z - none.force_B.z, 10.0);
  // The vehicle still stands still over the ground: p_W' = 0.
  const State<double> d = Derivative<double>(windy, still, {4, 4, 4, 4}, st, ct);
  EXPECT_EQ(d[kPx], 0.0);
  EXPECT_EQ(d[kPy], 0.0);
  EXPECT_EQ(d[kPz], 0.0);
}

// The lateral derivatives at one state, against hand values: V = 10 m/s, sideslip 0.1 rad, no
// rates, Q S = 0.5 * 1.225 * 10^2 * 0.5 = 30.625 N, b = 1.6 m, and docs/model.md's CY_beta -0.2,
// Cl_beta -0.06, Cn_beta 0.03, Cn_r -0.06. In FRD: Y = Q S CY_beta beta, L = Q S b Cl_beta beta,
// N = Q S b Cn_beta beta (+ Q S b^2 / (2 V) Cn_r r); FLU flips y and z.
TEST(AeroWrench, SideslipDerivativesMatchHandValues) {
  const SimParams p = PaperParams();
  ASSERT_DOUBLE_EQ(p.aero.cy_beta_per_rad(), -0.2);
  ASSERT_DOUBLE_EQ(p.aero.cl_beta_per_rad(), -0.06);
  ASSERT_DOUBLE_EQ(p.aero.cn_beta_per_rad(), 0.03);
  ASSERT_DOUBLE_EQ(p.aero.cn_r(), -0.06);
  ASSERT_DOUBLE_EQ(p.aero.wing_span_m(), 1.6);
  const double V = 10, beta = 0.1;
  // Air from the right (FRD v > 0 is FLU v < 0): positive sideslip.
  const Wrench<double> w =
      AeroWrench<double>(p, V * std::cos(beta), -V * std::sin(beta), 0.0, 0, 0, 0);
  EXPECT_NEAR(w.force_B.y, -(30.625 * -0.2 * 0.1), 1e-12);         // +0.6125 N: pushed left
  EXPECT_NEAR(w.moment_B.x, 30.625 * 1.6 * -0.06 * 0.1, 1e-12);    // -0.294 N m: rolls left
  EXPECT_NEAR(w.moment_B.z, -(30.625 * 1.6 * 0.03 * 0.1), 1e-12);  // -0.147 N m FLU: nose right
  // Yaw rate alone, at beta = 0: FLU r = 1 rad/s (nose left) is FRD r = -1.
  const Wrench<double> r = AeroWrench<double>(p, V, 0.0, 0.0, 0, 0, 1.0);
  const double damp = 0.25 * 1.225 * 0.5 * V;                            // Q S / (2 V) = 1.53125
  EXPECT_NEAR(r.moment_B.z, -(damp * 1.6 * 1.6 * -0.06 * -1.0), 1e-12);  // -0.2352: opposes r
  EXPECT_NEAR(r.force_B.y, 0.0, 1e-12);
  EXPECT_NEAR(r.moment_B.x, 0.0, 1e-12);
}

// The post-stall blend is continuous across the stall: refining the alpha grid tenfold shrinks
// the largest change between neighbours about tenfold (a jump would not shrink), and that
// change stays within what the steepest attached-flow slope allows.
TEST(AeroWrench, StallBlendHasNoJumpAcrossTheStall) {
  const SimParams p = PaperParams();
  const double V = 10;
  auto largest_step = [&](double da, int component) {
    double worst = 0, prev = 0;
    bool first = true;
    for (double aw = -0.7; aw <= 0.7; aw += da) {  // wing alpha through both stalls (+-0.3)
      const double a = aw - p.aero.wing_incidence_rad();
      const Wrench<double> w =
          AeroWrench<double>(p, V * std::cos(a), 0.0, -V * std::sin(a), 0, 0, 0);
      const double f[3] = {w.force_B.x, w.force_B.z, w.moment_B.y};
      if (!first) worst = std::max(worst, std::abs(f[component] - prev));
      prev = f[component];
      first = false;
    }
    return worst;
  };
  for (int c = 0; c < 3; ++c) {
    const double coarse = largest_step(1e-3, c), fine = largest_step(1e-4, c);
    EXPECT_GT(coarse, 0.0);
    EXPECT_LT(fine, 0.2 * coarse) << "component " << c;
    // Q S = 30.6 N; |dC/dalpha| stays below about 20 / rad even in the blend (M = 50).
    EXPECT_LT(fine / 1e-4, 30.625 * 20) << "component " << c;
  }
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

// R_WB of docs/model.md's ZYX convention, R = Rz(yaw) Ry(pitch) Rx(roll), written out by hand (not
// through the code under test): single rotations by 90 deg, a yaw-then-pitch pair that an XYZ
// order would get wrong, and a general case against the closed form.
TEST(Euler, RotationMatchesTheZyxConventionWrittenOut) {
  auto R_of = [](double roll, double pitch, double yaw) {
    const auto q = QuaternionFromEuler(roll, pitch, yaw);
    return RotationFromQuaternion(q[0], q[1], q[2], q[3]);
  };
  auto expect = [](const Rotation<double>& R, const std::array<double, 9>& m, const char* what) {
    const std::array<double, 9> got = {R.r00, R.r01, R.r02, R.r10, R.r11,
                                       R.r12, R.r20, R.r21, R.r22};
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
         {cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf, sp * ct, sp * st * sf + cp * cf,
          sp * st * cf - cp * sf, -st, ct * sf, ct * cf},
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
