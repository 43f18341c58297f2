#include "protocol/ramp_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie {
namespace {

// v = 2 m/s, a = 4 m/s^2: t_acc = 0.5 s, d_acc = 0.5 m, so moves under 1 m are triangles.
constexpr double kV = 2, kA = 4;

TEST(RampProfile, LongMoveCruises) {
  const RampProfile p = ramp_profile(10, kV, kA);
  EXPECT_DOUBLE_EQ(p.ramp_time, 0.5);
  EXPECT_DOUBLE_EQ(p.peak_speed, kV);
  EXPECT_DOUBLE_EQ(p.duration, 2 * 0.5 + (10 - 1) / kV);
  EXPECT_DOUBLE_EQ(p.length, 10);
  EXPECT_DOUBLE_EQ(p.acceleration, kA);
}

TEST(RampProfile, ShortMoveIsATriangle) {
  const RampProfile p = ramp_profile(0.25, kV, kA);
  EXPECT_DOUBLE_EQ(p.ramp_time, 0.25);  // sqrt(0.25 / 4)
  EXPECT_DOUBLE_EQ(p.peak_speed, 1.0);
  EXPECT_DOUBLE_EQ(p.duration, 0.5);
}

TEST(RampProfile, TheTwoShapesMeetAtTwiceTheRampDistance) {
  const double below = ramp_profile(std::nextafter(1.0, 0.0), kV, kA).duration;
  const double at = ramp_profile(1.0, kV, kA).duration;
  EXPECT_NEAR(below, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(at, 1.0);
}

TEST(RampProfile, NoMoveTakesNoTime) {
  for (double d : {0.0, -1.0, std::nan("")}) {
    const RampProfile p = ramp_profile(d, kV, kA);
    EXPECT_EQ(p.length, 0);
    EXPECT_EQ(p.duration, 0);
    EXPECT_EQ(ramp_state(p, 1).distance, 0);
  }
}

TEST(RampProfile, StateFollowsTheProfile) {
  const RampProfile p = ramp_profile(10, kV, kA);  // cruise from 0.5 s to 5 s, rest at 5.5 s
  EXPECT_DOUBLE_EQ(ramp_state(p, -1).distance, 0);
  EXPECT_DOUBLE_EQ(ramp_state(p, -1).speed, 0);
  const RampState accelerating = ramp_state(p, 0.25);
  EXPECT_DOUBLE_EQ(accelerating.distance, 0.125);
  EXPECT_DOUBLE_EQ(accelerating.speed, 1);
  EXPECT_DOUBLE_EQ(accelerating.acceleration, kA);
  const RampState cruising = ramp_state(p, 2);
  EXPECT_DOUBLE_EQ(cruising.distance, 0.5 + 2 * 1.5);
  EXPECT_DOUBLE_EQ(cruising.speed, kV);
  EXPECT_DOUBLE_EQ(cruising.acceleration, 0);
  const RampState braking = ramp_state(p, 5.25);
  EXPECT_DOUBLE_EQ(braking.distance, 10 - 0.125);
  EXPECT_DOUBLE_EQ(braking.speed, 1);
  EXPECT_DOUBLE_EQ(braking.acceleration, -kA);
  const RampState done = ramp_state(p, 6);
  EXPECT_DOUBLE_EQ(done.distance, 10);
  EXPECT_DOUBLE_EQ(done.speed, 0);
}

TEST(RampProfile, StateIsContinuousAcrossItsPhases) {
  for (double d : {0.3, 10.0}) {
    const RampProfile p = ramp_profile(d, kV, kA);
    for (double tau : {p.ramp_time, p.duration - p.ramp_time, p.duration}) {
      const RampState before = ramp_state(p, tau - 1e-9), after = ramp_state(p, tau + 1e-9);
      EXPECT_NEAR(before.distance, after.distance, 1e-6) << "d " << d << " tau " << tau;
      EXPECT_NEAR(before.speed, after.speed, 1e-6) << "d " << d << " tau " << tau;
    }
  }
}

}  // namespace
}  // namespace aerie
