// The servo law: the phases of its table on crafted inputs (centring, contact, stalled descent,
// retries, time-out, lost target, off-centre), the cone, the lever of the pad under a tilted
// body, a moving target's velocity fed forward, and whole picks on a MAV that follows its
// reference exactly (static and moving targets).
#include "agent/pickup/servo.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie::pickup {
namespace {

using namespace std::chrono_literals;

constexpr double kAltitude = 5.0;
constexpr Duration kStep = 10ms;

estimation::Estimate at(const Eigen::Vector3d& p,
                        const Eigen::Vector3d& v = Eigen::Vector3d::Zero(), Time t = Time{}) {
  estimation::Estimate e;
  e.stamp = t;
  e.position = p;
  e.velocity = v;
  return e;
}

ServoTarget target(const Eigen::Vector3d& p, Time t, Eigen::Vector2d v = Eigen::Vector2d::Zero()) {
  return {p, v, t, t};
}

TEST(Servo, TableHasOneRowPerPhaseAndEvent) {
  const auto table = Servo::table();
  for (std::size_t i = 0; i < table.size(); ++i)
    for (std::size_t j = i + 1; j < table.size(); ++j)
      EXPECT_FALSE(table[i].from == table[j].from && table[i].event == table[j].event);
  for (ServoPhase p : {ServoPhase::kAlign, ServoPhase::kDescend, ServoPhase::kLift}) {
    bool gives_up = false;
    for (const ServoTransition& t : table)
      gives_up = gives_up || (t.from == p && t.event == ServoEvent::kGiveUp);
    EXPECT_TRUE(gives_up) << name_of(p);
  }
}

TEST(Servo, StaysInsideTheConeWhileFarOff) {
  ServoConfig c;
  const Time t0{};
  Servo s(c, kAltitude, t0, at({0, 0, kAltitude}));
  // Target 3 m away: the pad may not go below 3 / tan(35 deg) = 4.28 m over it.
  const Eigen::Vector3d obj(3, 0, 0);
  Time t = t0;
  for (int i = 0; i < 500; ++i) {
    t += kStep;
    s.update(t, at({0, 0, kAltitude}, Eigen::Vector3d::Zero(), t), target(obj, t), false, kStep, 5);
  }
  EXPECT_EQ(s.phase(), ServoPhase::kAlign);
  EXPECT_FALSE(s.magnet());
  const double floor = 3 / std::tan(c.cone_half_angle_deg * M_PI / 180);
  EXPECT_GE(s.horizon().front().position.z() - c.pad_offset_m, floor - 1e-9);
  // The reference has moved towards the target at the approach speed (5 s: it got there).
  EXPECT_NEAR(s.horizon().front().position.x(), 3.0, 1e-6);
}

TEST(Servo, CentredAndSlowTurnsTheMagnetOnThenContactLiftsAndHolds) {
  ServoConfig c;
  const Time t0{};
  const Eigen::Vector3d obj(1, 2, 0);
  const Eigen::Vector3d ball(1.01, 2, c.ball_height_m + c.pad_offset_m);
  Servo s(c, kAltitude, t0, at(ball));
  Time t = t0 + kStep;
  EXPECT_EQ(s.update(t, at(ball), target(obj, t), false, kStep, 3), ServoPhase::kDescend);
  EXPECT_TRUE(s.magnet());
  // Too fast against the disc: not centred.
  Servo fast(c, kAltitude, t0, at(ball));
  EXPECT_EQ(fast.update(t, at(ball, {0.3, 0, 0}), target(obj, t), false, kStep, 3),
            ServoPhase::kAlign);
  // Descending: the reference goes down at the contact speed.
  t += kStep;
  s.update(t, at(ball), target(obj, t), false, kStep, 3);
  EXPECT_LT(s.horizon()[1].velocity.z(), 0);
  EXPECT_NEAR(s.horizon()[1].velocity.z(), -c.contact_speed_mps, 1e-9);
  // Contact: lift, the magnet stays on.
  t += kStep;
  EXPECT_EQ(s.update(t, at(ball), target(obj, t), true, kStep, 3), ServoPhase::kLift);
  EXPECT_TRUE(s.magnet());
  EXPECT_TRUE(s.touched());
  ASSERT_TRUE(s.contact_offset_m());
  EXPECT_NEAR(*s.contact_offset_m(), 0.01, 1e-9);
  EXPECT_GT(s.horizon()[1].velocity.z(), 0);
  // Up at the altitude with the contact: picked.
  t += kStep;
  EXPECT_EQ(s.update(t, at({1, 2, kAltitude}), std::nullopt, true, kStep, 3), ServoPhase::kPicked);
  EXPECT_TRUE(s.magnet());
}

TEST(Servo, EmptyLiftsRetryThenGiveUp) {
  ServoConfig c;
  c.retries = 1;
  const Time t0{};
  const Eigen::Vector3d obj(0, 0, 0);
  const Eigen::Vector3d ball(0, 0, c.ball_height_m + c.pad_offset_m);
  Servo s(c, kAltitude, t0, at(ball));
  Time t = t0;
  auto step = [&](const Eigen::Vector3d& p, bool contact) {
    t += kStep;
    return s.update(t, at(p), target(obj, t), contact, kStep, 3);
  };
  EXPECT_EQ(step(ball, false), ServoPhase::kDescend);
  EXPECT_EQ(step(ball, true), ServoPhase::kLift);
  EXPECT_EQ(step({0, 0, kAltitude}, false), ServoPhase::kAlign);  // lost it on the way up
  EXPECT_FALSE(s.magnet());
  EXPECT_EQ(step(ball, false), ServoPhase::kDescend);
  EXPECT_EQ(step(ball, true), ServoPhase::kLift);
  // Not yet hold_check_height over the touch: still lifting; above it without contact: empty,
  // without climbing to the altitude first.
  EXPECT_EQ(step(ball + Eigen::Vector3d(0, 0, 0.4), false), ServoPhase::kLift);
  EXPECT_EQ(step(ball + Eigen::Vector3d(0, 0, 0.6), false), ServoPhase::kFailed);
  EXPECT_EQ(s.reason(), "not held after the lift");
  EXPECT_FALSE(s.magnet());
  EXPECT_EQ(s.lifts(), 2);
}

TEST(Servo, StalledDescentLiftsOnlyWhenConfigured) {
  for (bool lift : {true, false}) {
    ServoConfig c;
    c.lift_on_stalled_descent = lift;
    const Time t0{};
    const Eigen::Vector3d obj(0, 0, 0);
    // Standing on the ground beside nothing the Hall sensors see: the pad 5 cm over the disc.
    const Eigen::Vector3d ball(0, 0, c.ball_height_m + c.pad_offset_m);
    const Eigen::Vector3d down(0, 0, 0.05 + c.pad_offset_m);
    Servo s(c, kAltitude, t0, at(ball));
    Time t = t0 + kStep;
    ASSERT_EQ(s.update(t, at(ball), target(obj, t), false, kStep, 3), ServoPhase::kDescend);
    for (int i = 0; i < 600; ++i) {
      t += kStep;
      s.update(t, at(down, Eigen::Vector3d::Zero(), t), target(obj, t), false, kStep, 3);
    }
    EXPECT_EQ(s.phase(), lift ? ServoPhase::kLift : ServoPhase::kDescend) << lift;
  }
}

TEST(Servo, OffCentreGoesBackUpLostAndTimeOutFail) {
  ServoConfig c;
  const Time t0{};
  const Eigen::Vector3d obj(0, 0, 0);
  const Eigen::Vector3d ball(0, 0, c.ball_height_m + c.pad_offset_m);
  {
    Servo s(c, kAltitude, t0, at(ball));
    Time t = t0 + kStep;
    ASSERT_EQ(s.update(t, at(ball), target(obj, t), false, kStep, 3), ServoPhase::kDescend);
    t += kStep;
    EXPECT_EQ(s.update(t, at({0.15, 0, 0.6}), target(obj, t), false, kStep, 3), ServoPhase::kAlign);
    EXPECT_FALSE(s.magnet());
  }
  {
    Servo s(c, kAltitude, t0, at(ball));
    const Time seen = t0;
    Time t = t0 + c.lost_after + kStep;
    EXPECT_EQ(s.update(t, at({1, 0, 3}), ServoTarget{obj, {0, 0}, seen, seen}, false, kStep, 3),
              ServoPhase::kFailed);
    EXPECT_EQ(s.reason(), "target lost");
  }
  {
    Servo s(c, kAltitude, t0, at(ball));
    EXPECT_EQ(s.update(t0 + kStep, at(ball), std::nullopt, false, kStep, 3), ServoPhase::kFailed);
    EXPECT_EQ(s.reason(), "target lost");
  }
  {
    Servo s(c, kAltitude, t0, at({3, 0, kAltitude}));
    const Time t = t0 + c.timeout + kStep;
    EXPECT_EQ(s.update(t, at({3, 0, kAltitude}), target(obj, t), false, kStep, 3),
              ServoPhase::kFailed);
    EXPECT_EQ(s.reason(), "time-out");
  }
}

TEST(Servo, ThePadNotTheBodyGoesOverTheTarget) {
  ServoConfig c;
  const Time t0{};
  estimation::Estimate e = at({0, 0, kAltitude});
  e.orientation = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY());  // pitched forward
  Servo s(c, kAltitude, t0, e);
  const Eigen::Vector3d obj(0, 0, 0);
  Time t = t0;
  for (int i = 0; i < 300; ++i) {
    t += kStep;
    e.stamp = t;
    s.update(t, e, target(obj, t), false, kStep, 3);
  }
  const Eigen::Vector3d lever = e.orientation * Eigen::Vector3d(0, 0, c.pad_offset_m);
  EXPECT_NEAR(s.horizon().front().position.x(), lever.x(), 1e-9);
  EXPECT_GT(lever.x(), 0.05);
}

// A MAV that is wherever its reference said one step ago: the servo alone takes it from the
// exploration altitude onto the disc and back up. `v`: the disc's velocity.
void fly_pick(const Eigen::Vector2d& v) {
  ServoConfig c;
  const Time t0{};
  Eigen::Vector3d obj(2, -1, 0);
  Eigen::Vector3d p(0, 0, kAltitude), vel = Eigen::Vector3d::Zero();
  Servo s(c, kAltitude, t0, at(p));
  Time t = t0;
  bool contact = false;
  double contact_offset = 1e9, contact_speed = 0;
  for (int i = 0; i < 6000 && !s.done(); ++i) {
    t += kStep;
    obj.head<2>() += v * to_seconds(kStep);
    const Eigen::Vector3d pad = p - Eigen::Vector3d(0, 0, c.pad_offset_m);
    const bool touching = !contact && (pad.head<2>() - obj.head<2>()).norm() < 0.1 &&
                          pad.z() - obj.z() < 0.05 && s.magnet();
    if (touching) {
      contact = true;
      contact_offset = (pad.head<2>() - obj.head<2>()).norm();
      contact_speed = -vel.z();
    }
    s.update(t, at(p, vel, t), target(obj, t, v), contact, kStep, 3);
    p = s.horizon()[1].position;
    vel = s.horizon()[1].velocity;
    p.z() = std::max(p.z(), c.pad_offset_m + 0.05);  // the legs stand on the ground
  }
  EXPECT_EQ(s.phase(), ServoPhase::kPicked) << s.reason();
  EXPECT_TRUE(contact);
  EXPECT_LT(contact_offset, 0.05);
  EXPECT_LE(contact_speed, c.contact_speed_mps + 1e-9);
  EXPECT_LT(to_seconds(t - t0), to_seconds(c.timeout));
}

TEST(Servo, PicksAStaticDisc) { fly_pick({0, 0}); }
TEST(Servo, PicksAMovingDisc) { fly_pick({1.0, 0.9}); }

TEST(Servo, RefusesABadConfig) {
  ServoConfig c;
  c.ball_radius_m = 0;
  EXPECT_THROW(Servo(c, kAltitude, Time{}, at({0, 0, 5})), std::invalid_argument);
  c = {};
  c.cone_half_angle_deg = 89.5;
  EXPECT_THROW(Servo(c, kAltitude, Time{}, at({0, 0, 5})), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::pickup
