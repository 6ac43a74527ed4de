// Tilt schedules of Eq. 12 (with MODEL.md's corrections).
#include "common/sim/tilt.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/sim/simd.h"

namespace truav::sim {
namespace {

const config::TiltSchedule kAll[] = {config::TILT_LINEAR, config::TILT_POWER, config::TILT_SINE,
                                     config::TILT_QUADRATIC};

TEST(Tilt, EveryScheduleIsMonotoneFromZeroToHalfPiAtFourSeconds) {
  for (config::TiltSchedule s : kAll) {
    EXPECT_DOUBLE_EQ(TiltAngle(s, 0.0, 4.0), 0.0) << TiltScheduleName(s);
    EXPECT_NEAR(TiltAngle(s, 4.0, 4.0), kPi / 2, 1e-12) << TiltScheduleName(s);
    double prev = -1;
    for (double t = 0; t <= 5.0; t += 0.01) {
      const double i = TiltAngle(s, t, 4.0);
      EXPECT_GE(i, prev) << TiltScheduleName(s) << " t " << t;
      EXPECT_GE(i, 0.0);
      EXPECT_LE(i, kPi / 2);
      prev = i;
    }
  }
}

TEST(Tilt, FormulasMatchEq12AsCorrected) {
  const double t = 2.0;
  EXPECT_NEAR(TiltAngle(config::TILT_LINEAR, t, 4.0), 0.125 * kPi * t, 1e-15);
  EXPECT_NEAR(TiltAngle(config::TILT_POWER, t, 4.0), 0.1984 * std::pow(t, 1.5), 1e-15);
  EXPECT_NEAR(TiltAngle(config::TILT_SINE, t, 4.0), 0.5 * kPi * std::sin(0.125 * kPi * t), 1e-15);
  EXPECT_NEAR(TiltAngle(config::TILT_QUADRATIC, t, 4.0), 0.03125 * kPi * t * t, 1e-15);
  // The power schedule as printed (t^(2/3)) would reach only 0.5 rad at 4 s.
  EXPECT_LT(0.1984 * std::pow(4.0, 2.0 / 3.0), 0.51);
  // Sine is the fastest early on, quadratic the slowest.
  EXPECT_GT(TiltAngle(config::TILT_SINE, 1.0, 4.0), TiltAngle(config::TILT_LINEAR, 1.0, 4.0));
  EXPECT_LT(TiltAngle(config::TILT_QUADRATIC, 1.0, 4.0), TiltAngle(config::TILT_POWER, 1.0, 4.0));
}

TEST(Tilt, DurationRescalesTime) {
  EXPECT_NEAR(TiltAngle(config::TILT_LINEAR, 3.0, 6.0), TiltAngle(config::TILT_LINEAR, 2.0, 4.0),
              1e-15);
}

TEST(Tilt, NamesParse) {
  for (config::TiltSchedule s : kAll) EXPECT_EQ(ParseTiltSchedule(TiltScheduleName(s)), s);
  EXPECT_EQ(ParseTiltSchedule("cubic"), config::TILT_SCHEDULE_UNSPECIFIED);
}

}  // namespace
}  // namespace truav::sim
