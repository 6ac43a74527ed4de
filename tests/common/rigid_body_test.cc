// Eq. 1's coupling terms, omega x (m v) and omega x (J omega), and the attitude kinematics
// q' = 0.5 q (0, omega), against physics identities and hand values rather than the code's own
// formulas: a torque-free spin about a non-principal axis keeps the world angular momentum and
// the rotational energy, a free fall accelerates at (0, 0, -g) whatever the attitude and rotation,
// and body rates turn the Euler angles at the rates of the ZYX kinematics.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <array>
#include <cmath>

#include "common/sim/dynamics.h"
#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

using testing::kDeg;
using testing::PaperParams;

// The paper's airframe with no aerodynamics (zero air density) and the motors off: the only
// force is gravity, at the centre of mass, and there is no moment.
SimParams NoForces() {
  SimParams p = PaperParams();
  p.aero.set_air_density_kg_m3(0);
  return p;
}

State<double> At(const std::array<double, 4>& q, const std::array<double, 3>& w_B) {
  State<double> x{};
  x[kPz] = 100.0;
  x[kQw] = q[0], x[kQx] = q[1], x[kQy] = q[2], x[kQz] = q[3];
  x[kWx] = w_B[0], x[kWy] = w_B[1], x[kWz] = w_B[2];
  return x;  // motors at 0 N
}

const StageTilt<double> kNoTilt{{0, 0, 0}, {1, 1, 1}};
const std::array<double, 4> kOff = {0, 0, 0, 0};

void Integrate(const SimParams& p, State<double>* x, double h, int steps) {
  for (int k = 0; k < steps; ++k) Rk4Step(p, *x, kOff, h, kNoTilt);
}

// R_WB v for a unit quaternion, written out (not through RotationFromQuaternion).
std::array<double, 3> Rotate(const State<double>& x, const std::array<double, 3>& v) {
  const double w = x[kQw], a = x[kQx], b = x[kQy], c = x[kQz];
  // v + 2 w (u x v) + 2 u x (u x v), u = (a, b, c)
  const double tx = 2 * (b * v[2] - c * v[1]), ty = 2 * (c * v[0] - a * v[2]),
               tz = 2 * (a * v[1] - b * v[0]);
  return {v[0] + w * tx + (b * tz - c * ty), v[1] + w * ty + (c * tx - a * tz),
          v[2] + w * tz + (a * ty - b * tx)};
}

// Euler's equations at one state, by hand: J = diag(0.13, 0.05, 0.18), omega = (1, 0.5, 2):
// J omega = (0.13, 0.025, 0.36), omega x J omega = (0.13, -0.10, -0.04), and
// omega' = -J^-1 (omega x J omega) = (-1, 2, 0.2222).
TEST(RigidBody, EulersEquationsAtOneStateMatchHandValues) {
  const SimParams p = NoForces();
  ASSERT_DOUBLE_EQ(p.inertia_kg_m2(0, 0), 0.13);
  ASSERT_DOUBLE_EQ(p.inertia_kg_m2(1, 1), 0.05);
  ASSERT_DOUBLE_EQ(p.inertia_kg_m2(2, 2), 0.18);
  const State<double> d = Derivative<double>(p, At({1, 0, 0, 0}, {1.0, 0.5, 2.0}), kOff, 0.0, 1.0);
  EXPECT_NEAR(d[kWx], -1.0, 1e-12);
  EXPECT_NEAR(d[kWy], 2.0, 1e-12);
  EXPECT_NEAR(d[kWz], 0.04 / 0.18, 1e-12);
  // q' = 0.5 q (0, omega) at q = 1: (0, 0.5, 0.25, 1).
  EXPECT_NEAR(d[kQw], 0.0, 1e-15);
  EXPECT_NEAR(d[kQx], 0.5, 1e-15);
  EXPECT_NEAR(d[kQy], 0.25, 1e-15);
  EXPECT_NEAR(d[kQz], 1.0, 1e-15);
}

// A torque-free body spinning about a non-principal axis tumbles (its body rates change), but its
// angular momentum in the world frame, R J omega, and its energy 0.5 omega^T J omega stay what
// they were: J omega = (0.13, 0.025, 0.36) N m s in B at the start and 0.43125 J here, to RK4's
// error (h = 1 ms over 3 s). Also with a product of inertia, where J^-1 is not diagonal.
TEST(RigidBody, TorqueFreeSpinKeepsWorldAngularMomentumAndEnergy) {
  for (const double ixz : {0.0, 0.02}) {
    SimParams p = NoForces();
    p.inertia_kg_m2(0, 2) = p.inertia_kg_m2(2, 0) = ixz;
    p.inertia_inv = p.inertia_kg_m2.inverse();
    const Eigen::Matrix3d J = p.inertia_kg_m2;
    const std::array<double, 4> q0 = QuaternionFromEuler(0.3, -0.2, 0.5);
    State<double> x = At(q0, {1.0, 0.5, 2.0});
    auto momentum_W = [&](const State<double>& s) {
      const Eigen::Vector3d h = J * Eigen::Vector3d(s[kWx], s[kWy], s[kWz]);
      return Rotate(s, {h.x(), h.y(), h.z()});
    };
    auto energy = [&](const State<double>& s) {
      const Eigen::Vector3d w(s[kWx], s[kWy], s[kWz]);
      return 0.5 * w.dot(J * w);
    };
    // The start by hand (ixz = 0): J omega = (0.13, 0.025, 0.36), energy
    // 0.5 (0.13 + 0.0125 + 0.72) = 0.43125 J.
    if (ixz == 0.0) {
      const std::array<double, 3> h_B = Rotate(At({q0[0], -q0[1], -q0[2], -q0[3]}, {}),
                                               momentum_W(x));  // back to B: R^T
      EXPECT_NEAR(h_B[0], 0.13, 1e-12);
      EXPECT_NEAR(h_B[1], 0.025, 1e-12);
      EXPECT_NEAR(h_B[2], 0.36, 1e-12);
      EXPECT_NEAR(energy(x), 0.43125, 1e-12);
    }
    const std::array<double, 3> h0 = momentum_W(x);
    const double e0 = energy(x);
    double worst_h = 0, worst_e = 0, rate_change = 0;
    for (int k = 0; k < 30; ++k) {
      Integrate(p, &x, 1e-3, 100);  // 0.1 s
      const std::array<double, 3> h = momentum_W(x);
      for (int i = 0; i < 3; ++i) worst_h = std::max(worst_h, std::abs(h[i] - h0[i]));
      worst_e = std::max(worst_e, std::abs(energy(x) - e0));
      rate_change = std::max(rate_change, std::abs(x[kWy] - 0.5));
    }
    EXPECT_GT(rate_change, 0.1) << "ixz " << ixz << ": the body does not tumble";
    EXPECT_LT(worst_h, 1e-9) << "ixz " << ixz;
    EXPECT_LT(worst_e, 1e-9) << "ixz " << ixz;
  }
}

// In free fall the world velocity R v_B changes at (0, 0, -g) in any attitude, also while the
// body rotates (the omega x v term of Eq. 1 turns v_B so that R v_B keeps its direction): after
// 1 s from v_W = (1, -2, 0.5) m/s it is (1, -2, -9.31) m/s, and the body has moved by
// v t - 0.5 g t^2 = (1, -2, -4.405) m.
TEST(RigidBody, FreeFallAcceleratesAtGInAnyAttitudeWhileRotating) {
  const SimParams p = NoForces();
  ASSERT_DOUBLE_EQ(p.gravity_m_s2, 9.81);
  for (const auto& euler : {std::array<double, 3>{0, 0, 0},
                            {40 * kDeg, -25 * kDeg, 120 * kDeg},
                            {170 * kDeg, 80 * kDeg, -60 * kDeg}}) {
    const std::array<double, 4> q = QuaternionFromEuler(euler[0], euler[1], euler[2]);
    State<double> x = At(q, {0.7, -1.1, 0.4});
    // v_B = R^T v_W for v_W = (1, -2, 0.5).
    const std::array<double, 3> v_B = Rotate(At({q[0], -q[1], -q[2], -q[3]}, {}), {1, -2, 0.5});
    x[kVx] = v_B[0], x[kVy] = v_B[1], x[kVz] = v_B[2];
    const double z0 = x[kPz];
    Integrate(p, &x, 1e-3, 1000);
    const std::array<double, 3> v_W = Rotate(x, {x[kVx], x[kVy], x[kVz]});
    EXPECT_NEAR(v_W[0], 1.0, 1e-9) << euler[0];
    EXPECT_NEAR(v_W[1], -2.0, 1e-9) << euler[0];
    EXPECT_NEAR(v_W[2], 0.5 - 9.81, 1e-9) << euler[0];
    EXPECT_NEAR(x[kPx], 1.0, 1e-9) << euler[0];
    EXPECT_NEAR(x[kPy], -2.0, 1e-9) << euler[0];
    EXPECT_NEAR(x[kPz] - z0, 0.5 - 0.5 * 9.81, 1e-9) << euler[0];
  }
}

// A rate about one principal axis from a level attitude stays constant (no torque) and turns the
// matching Euler angle at that rate: yaw 0.5 rad/s for 2 s is a heading of 1 rad, and roll and
// pitch likewise.
TEST(RigidBody, ABodyRateAboutOneAxisTurnsItsEulerAngleAtThatRate) {
  const SimParams p = NoForces();
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, 3> w{0, 0, 0};
    w[axis] = 0.5;
    State<double> x = At({1, 0, 0, 0}, w);
    Integrate(p, &x, 1e-3, 2000);
    const Vec3<double> e = EulerFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
    const double angles[3] = {e.x, e.y, e.z};
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(angles[k], k == axis ? 1.0 : 0.0, 1e-9) << "rate axis " << axis << " angle " << k;
    }
    EXPECT_NEAR(x[kWx + axis], 0.5, 1e-12);
  }
}

// Away from level the ZYX kinematics mix the body rates: yaw' = (q sin(roll) + r cos(roll)) /
// cos(pitch), pitch' = q cos(roll) - r sin(roll), roll' = p + (q sin(roll) + r cos(roll))
// tan(pitch). Body yaw rate r = 0.5 rad/s at roll 30 deg: yaw' = 0.4330, pitch' = -0.25; at
// pitch 20 deg: yaw' = 0.5 / cos(20 deg) = 0.5321, roll' = 0.5 tan(20 deg) = 0.1820.
TEST(RigidBody, EulerRatesOfAYawRateAwayFromLevelMatchTheZyxKinematics) {
  const SimParams p = NoForces();
  struct Case {
    double roll, pitch;
    double roll_rate, pitch_rate, yaw_rate;
  };
  for (const Case& c : {Case{30 * kDeg, 0, 0, -0.25, 0.4330127018922193},
                        Case{0, 20 * kDeg, 0.18198511713310117, 0, 0.532088886237956}}) {
    State<double> x = At(QuaternionFromEuler(c.roll, c.pitch, 0.0), {0, 0, 0.5});
    const double h = 1e-6;
    Rk4Step(p, x, kOff, h, kNoTilt);
    const Vec3<double> e = EulerFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
    EXPECT_NEAR((e.x - c.roll) / h, c.roll_rate, 1e-5) << c.roll << " " << c.pitch;
    EXPECT_NEAR((e.y - c.pitch) / h, c.pitch_rate, 1e-5) << c.roll << " " << c.pitch;
    EXPECT_NEAR(e.z / h, c.yaw_rate, 1e-5) << c.roll << " " << c.pitch;
  }
}

}  // namespace
}  // namespace truav::sim
