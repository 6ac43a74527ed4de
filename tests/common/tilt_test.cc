// Tilt schedules of Eq. 12 (with docs/model.md's corrections).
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

// Eq. 12 as corrected in docs/model.md, at several times, against values computed by hand:
// linear 0.125 pi t, power 0.1984 t^1.5, sine 0.5 pi sin(0.125 pi t), quadratic 0.03125 pi t^2,
// each clamped to [0, pi/2] (power passes pi/2 just before 4 s: 0.1984 * 8 = 1.5872).
TEST(Tilt, Eq12AtSeveralTimesMatchesHandValues) {
  struct Row {
    double t, linear, power, sine, quadratic;
  };
  const Row rows[] = {
      {0.5, 0.19634954084936207, 0.07014499269370551, 0.3064471612161678, 0.02454369260617026},
      {1.0, 0.39269908169872414, 0.1984, 0.6011177298843463, 0.09817477042468103},
      {2.0, 0.7853981633974483, 0.5611599415496441, 1.1107207345395915, 0.39269908169872414},
      {3.0, 1.1780972450961724, 1.0309166406649957, 1.4512265760697154, 0.8835729338221293},
      {3.9, 1.5315264186250241, 1.5280535647155828, 1.569585299753732, 1.4932382581593986},
      {4.0, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966},
      {6.0, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966},
  };
  for (const Row& r : rows) {
    EXPECT_NEAR(TiltAngle(config::TILT_LINEAR, r.t, 4.0), r.linear, 1e-15) << "t " << r.t;
    EXPECT_NEAR(TiltAngle(config::TILT_POWER, r.t, 4.0), r.power, 1e-15) << "t " << r.t;
    EXPECT_NEAR(TiltAngle(config::TILT_SINE, r.t, 4.0), r.sine, 1e-15) << "t " << r.t;
    EXPECT_NEAR(TiltAngle(config::TILT_QUADRATIC, r.t, 4.0), r.quadratic, 1e-15) << "t " << r.t;
  }
  // Before the start the rotors stand upright.
  for (config::TiltSchedule s : kAll) EXPECT_EQ(TiltAngle(s, -1.0, 4.0), 0.0);
}

// Another duration stretches time: a 6 s quadratic schedule at 3 s is the 4 s one at 2 s.
TEST(Tilt, DurationRescalesTime) {
  EXPECT_NEAR(TiltAngle(config::TILT_LINEAR, 3.0, 6.0), 0.7853981633974483, 1e-15);
  EXPECT_NEAR(TiltAngle(config::TILT_QUADRATIC, 3.0, 6.0), 0.39269908169872414, 1e-15);
}

TEST(Tilt, NamesParse) {
  for (config::TiltSchedule s : kAll) EXPECT_EQ(ParseTiltSchedule(TiltScheduleName(s)), s);
  EXPECT_EQ(ParseTiltSchedule("cubic"), config::TILT_SCHEDULE_UNSPECIFIED);
}

}  // namespace
}  // namespace truav::sim
