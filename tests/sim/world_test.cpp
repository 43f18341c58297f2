// Physics of the simulated world: hover equilibrium, attitude step response, limits, free fall,
// ground contact and crashes, battery drain, collisions, gripper, moving objects, platform.
#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "aerie_msgs/body_state_t.hpp"
#include "protocol/constants.hpp"

namespace aerie::sim {
namespace {

Scenario bare(Eigen::Vector3d start = {0, 0, 10}) {
  Scenario s;
  s.objects.enabled = false;
  s.mavs = {MavStart{1, start, 0}};
  return s;
}

void run(World& w, double seconds) {
  const double dt = 1.0 / w.scenario().physics_rate_hz;
  const auto n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) w.step(dt);
}

hal::AttitudeThrustCommand thrust(double t, double roll = 0, double pitch = 0) {
  hal::AttitudeThrustCommand c;
  c.thrust_mps2 = t;
  c.roll_rad = roll;
  c.pitch_rad = pitch;
  return c;
}

using K = aerie_msgs::sim_event_kind_t;

const Event* find(const World& w, EventKind kind) {
  for (const Event& e : w.events())
    if (e.kind == kind) return &e;
  return nullptr;
}

TEST(SimWorld, HoverNeedsThrustEqualToG) {
  for (double t : {kG * 0.99, kG, kG * 1.01}) {
    World w(bare());
    ASSERT_TRUE(w.arm(1, true));
    w.command(1, thrust(t));
    run(w, 5);
    const MavState& m = w.mavs()[0];
    if (t == kG) {
      EXPECT_NEAR(m.position.z(), 10, 1e-6);
      EXPECT_NEAR(m.velocity.norm(), 0, 1e-6);
      EXPECT_NEAR(m.thrust_force_n, 3.5 * kG, 1e-9);
    } else {
      EXPECT_GT(std::abs(m.position.z() - 10), 1.0) << t;
    }
  }
}

TEST(SimWorld, RollAndPitchStepFollowTheFirstOrderModel) {
  World w(bare());
  ASSERT_TRUE(w.arm(1, true));
  const double ref = 0.2;
  w.command(1, thrust(kG, ref, -ref));
  const double dt = 1.0 / w.scenario().physics_rate_hz;
  for (int i = 1; i <= 800; ++i) {
    w.step(dt);
    const double t = i * dt;
    const MavState& m = w.mavs()[0];
    EXPECT_NEAR(m.roll, 0.75 * ref * (1 - std::exp(-t / 0.257)), 1e-9) << t;
    EXPECT_NEAR(m.pitch, -0.78 * ref * (1 - std::exp(-t / 0.259)), 1e-9) << t;
  }
  // After 2 s the MAV accelerates sideways as the tilt says: roll > 0 pushes towards -y.
  EXPECT_LT(w.mavs()[0].velocity.y(), -1.0);
  EXPECT_LT(w.mavs()[0].velocity.x(), -1.0);
}

TEST(SimWorld, TiltAndThrustAreLimited) {
  World w(bare({0, 0, 50}));
  ASSERT_TRUE(w.arm(1, true));
  w.command(1, thrust(100, 1.5, 0));
  run(w, 3);
  const MavState& m = w.mavs()[0];
  EXPECT_LE(std::abs(m.roll), 25 * M_PI / 180 + 1e-12);
  EXPECT_NEAR(m.thrust_force_n, 20 * 3.5, 1e-9);
  w.command(1, thrust(0));
  run(w, 0.01);
  EXPECT_NEAR(w.mavs()[0].thrust_force_n, 5 * 3.5, 1e-9);
}

TEST(SimWorld, FreeFallThenCrashWithImpactSpeed) {
  Scenario s = bare({0, 0, 20});
  s.mav.drag = 0;
  World w(s);
  run(w, 1.0);
  EXPECT_NEAR(w.mavs()[0].position.z(), 20 - kG / 2, 0.02);  // semi-implicit Euler at 400 Hz
  run(w, 3.0);
  const Event* crash = find(w, K::CRASH);
  ASSERT_NE(crash, nullptr);
  const double h = 20 - s.mav.leg_height_m;
  EXPECT_NEAR(crash->value, std::sqrt(2 * kG * h), 0.05);
  EXPECT_NEAR(crash->t_s, std::sqrt(2 * h / kG), 0.01);
  EXPECT_TRUE(w.mavs()[0].crashed);
  EXPECT_TRUE(w.mavs()[0].on_ground);
  EXPECT_NEAR(w.mavs()[0].position.z(), s.mav.leg_height_m, 1e-12);
  EXPECT_FALSE(w.arm(1, true)) << "a crashed MAV does not arm";
}

TEST(SimWorld, SoftTouchdownIsALandingNotACrash) {
  World w(bare({0, 0, 2}));
  ASSERT_TRUE(w.arm(1, true));
  w.command(1, thrust(kG - 0.3));
  run(w, 6);
  const Event* landed = find(w, K::LANDED);
  ASSERT_NE(landed, nullptr);
  EXPECT_LT(landed->value, 2.0);
  EXPECT_EQ(find(w, K::CRASH), nullptr);
  EXPECT_TRUE(w.mavs()[0].on_ground);
  EXPECT_NEAR(w.mavs()[0].velocity.norm(), 0, 1e-12);
  // Resting on the ground: no sinking, then take-off with thrust above g.
  w.command(1, thrust(kG + 1));
  run(w, 1);
  EXPECT_NE(find(w, K::TAKEOFF), nullptr);
  EXPECT_GT(w.mavs()[0].position.z(), 0.6);
}

TEST(SimWorld, BatteryDrainsWithThrust) {
  World w(bare());
  const double v0 = w.mavs()[0].voltage_v;
  EXPECT_NEAR(v0, 4 * 4.2 - 1.0 * 0.015, 1e-9);
  ASSERT_TRUE(w.arm(1, true));
  w.command(1, thrust(kG));
  run(w, 60);
  const MavState& m = w.mavs()[0];
  const double current = 1.0 + 0.15 * std::pow(3.5 * kG, 1.5);
  EXPECT_NEAR(m.current_a, current, 1e-9);
  EXPECT_NEAR(10 - m.charge_ah, current * 60 / 3600, 1e-6);
  EXPECT_LT(m.voltage_v, v0 - 0.4);  // sag under load plus the charge used
}

TEST(SimWorld, EmptyBatteryCutsThrust) {
  Scenario s = bare({0, 0, 1.5});
  s.battery.capacity_ah = 0.01;  // ~1 s of hover
  World w(s);
  ASSERT_TRUE(w.arm(1, true));
  w.command(1, thrust(kG));
  run(w, 5);
  const Event* empty = find(w, K::BATTERY_EMPTY);
  ASSERT_NE(empty, nullptr);
  EXPECT_NEAR(empty->t_s, 0.01 * 3600 / (1.0 + 0.15 * std::pow(3.5 * kG, 1.5)), 0.01);
  // No thrust from then on: it falls the 1.15 m to its legs and hits at ~4.7 m/s, a crash.
  const Event* crash = find(w, K::CRASH);
  ASSERT_NE(crash, nullptr);
  EXPECT_NEAR(crash->value, std::sqrt(2 * kG * 1.15), 0.1);
  EXPECT_FALSE(w.arm(1, true));
}

TEST(SimWorld, CollisionBetweenMavsIsRecorded) {
  Scenario s = bare();
  s.mavs = {MavStart{1, {-5, 0, 10}, 0}, MavStart{2, {5, 0, 10}, 0}};
  s.mav.collision_radius_m = 1.0;
  World w(s);
  ASSERT_TRUE(w.arm(1, true));
  ASSERT_TRUE(w.arm(2, true));
  w.command(1, thrust(kG / std::cos(0.2 * 0.78), 0, 0.2));
  w.command(2, thrust(kG / std::cos(0.2 * 0.78), 0, -0.2));
  run(w, 5);
  const Event* c = find(w, K::COLLISION);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->body, 1);
  EXPECT_EQ(c->other, 2);
  EXPECT_LT(c->value, 1.0);
}

TEST(SimWorld, GripperPicksCarriesAndDrops) {
  Scenario s = bare({0, 0, 0.8});
  s.objects.enabled = true;
  s.objects.static_count = 1;
  s.objects.moving_count = 0;
  s.objects.large_count = 0;
  World w(s);
  // Put the MAV right over the one disc.
  const ObjectState& disc = w.objects()[1];
  w.mavs()[0].position = disc.position + Eigen::Vector3d(0, 0, 0.45);
  ASSERT_TRUE(w.arm(1, true));
  w.set_magnet(1, true);
  w.command(1, thrust(kG - 0.5));
  run(w, 3);
  const Event* pick = find(w, K::PICKUP);
  std::ostringstream log;
  w.write_log(log);
  ASSERT_NE(pick, nullptr) << log.str();
  EXPECT_EQ(w.mavs()[0].carrying, 1);
  EXPECT_NEAR(w.total_mass(w.mavs()[0]), 4.0, 1e-12);
  EXPECT_TRUE(w.pad_contact(1));
  // Climb with the disc: a loaded MAV needs more than g of nominal thrust to hover.
  w.command(1, thrust(kG * 4.0 / 3.5 + 1));
  run(w, 2);
  EXPECT_GT(w.objects()[1].position.z(), 1.0);
  w.command(1, thrust(kG * 4.0 / 3.5));
  w.set_magnet(1, false);
  run(w, 2);
  ASSERT_NE(find(w, K::DROP), nullptr);
  const Event* landed = find(w, K::LANDED_OBJECT);
  ASSERT_NE(landed, nullptr);
  EXPECT_EQ(landed->detail, "outside red");
  EXPECT_EQ(landed->body, 1);
  EXPECT_NEAR(w.objects()[1].position.z(), 0.05, 1e-9);
  EXPECT_FALSE(w.objects()[1].delivered);
}

// --- the gripper's contact geometry, one failure mode at a time ---------------------------

// One static disc (its plate centred and 0.2 mm of paint unless a test changes them), no wind.
Scenario one_disc() {
  Scenario s = bare({0, 0, 5});
  s.objects.enabled = true;
  s.objects.static_count = 1;
  s.objects.moving_count = 0;
  s.objects.large_count = 0;
  s.objects.plate_tolerance_m = 0;
  s.objects.paint_min_m = s.objects.paint_max_m = 0.0002;
  return s;
}

// Brings MAV 1 over object `index` with its magnet on, the face 1 cm above the object's top and
// `offset` [m] [enu] from its centre, moving at `velocity` (relative to the object), tilted by
// `roll` [rad]; the thrust carries the weight, so it meets the object at that speed. Runs 0.5 s.
void touch(World& w, std::size_t index, const Eigen::Vector2d& offset,
           const Eigen::Vector3d& velocity, double roll = 0) {
  MavState& m = w.mavs()[0];
  const ObjectState& o = w.objects()[index];
  ASSERT_TRUE(w.arm(1, true));
  m.on_ground = false;
  m.roll = roll;
  const double descent_s = 0.01 / std::max(-velocity.z(), 1e-3);
  const Eigen::Vector3d goal =
      o.position + Eigen::Vector3d(offset.x(), offset.y(), 0.01) - velocity * descent_s;
  m.position += goal - w.magnet_face(m);
  m.velocity = o.velocity + velocity;
  w.set_magnet(1, true);
  w.command(
      1, thrust(w.total_mass(m) * kG / (3.5 * std::cos(roll)), roll / w.scenario().mav.roll_gain));
  run(w, 0.5);
}

const Event* failed_because(const World& w, const std::string& reason) {
  const Event* e = find(w, K::PICKUP_FAILED);
  if (e == nullptr || e->detail.rfind(reason, 0) != 0) return nullptr;
  return e;
}

TEST(SimGripper, WellCentredSlowContactHoldsEveryDiscAndIsSeen) {
  // The servo's envelope: within 5 cm of the disc's centre, 0.3 m/s down, 0.2 m/s sideways,
  // 10 deg of tilt, with the plate's tolerance and the paint of 50 seeded discs (the plate's
  // offset pointing away from the magnet: the worst case).
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Scenario s = one_disc();
    s.seed = seed;
    s.objects.plate_tolerance_m = Objects{}.plate_tolerance_m;
    s.objects.paint_min_m = Objects{}.paint_min_m;
    s.objects.paint_max_m = Objects{}.paint_max_m;
    World w(s);
    const ObjectState& disc = w.objects()[1];
    Eigen::Vector2d away = -disc.plate_offset;
    away = away.norm() > 0 ? away.normalized() : Eigen::Vector2d::UnitX();
    touch(w, 1, 0.05 * away, {0.2 * away.y(), -0.2 * away.x(), -0.3}, 10 * std::numbers::pi / 180);
    std::ostringstream log;
    w.write_log(log);
    ASSERT_NE(find(w, K::PICKUP), nullptr) << "seed " << seed << "\n" << log.str();
    EXPECT_TRUE(w.pad_contact(1)) << seed;
    // Lifted at 2 m/s^2 upwards and carried: still held, still seen.
    w.command(1, thrust(4.0 * (kG + 2) / 3.5));
    run(w, 2);
    EXPECT_EQ(w.mavs()[0].carrying, 1) << seed;
    EXPECT_TRUE(w.pad_contact(1)) << seed;
    EXPECT_EQ(find(w, K::LOST), nullptr) << seed;
  }
}

TEST(SimGripper, OffsetTooBigTouchesWithoutHolding) {
  World w(one_disc());
  touch(w, 1, {0.08, 0}, {0, 0, -0.2});
  EXPECT_EQ(find(w, K::PICKUP), nullptr);
  const Event* e = failed_because(w, "offset");
  ASSERT_NE(e, nullptr);
  EXPECT_NEAR(e->value, 0.08, 0.01);
  EXPECT_EQ(w.mavs()[0].carrying, -1);
  EXPECT_FALSE(w.pad_contact(1)) << "the edge is beyond the Hall sensors too";
}

TEST(SimGripper, TooFastSidewaysSlips) {
  World w(one_disc());
  touch(w, 1, {0, 0}, {0.5, 0, -0.2});
  EXPECT_EQ(find(w, K::PICKUP), nullptr);
  EXPECT_NE(failed_because(w, "slip"), nullptr);
}

TEST(SimGripper, TooHardBouncesOff) {
  World w(one_disc());
  touch(w, 1, {0, 0}, {0, 0, -0.8});  // 0.8 * sqrt(300 * 3.5) = 26 N
  EXPECT_EQ(find(w, K::PICKUP), nullptr);
  EXPECT_NE(failed_because(w, "too_hard"), nullptr);
}

TEST(SimGripper, TooMuchTiltDoesNotLatch) {
  World w(one_disc());
  touch(w, 1, {0, 0}, {0, 0, -0.2}, 20 * std::numbers::pi / 180);
  EXPECT_EQ(find(w, K::PICKUP), nullptr);
  EXPECT_NE(failed_because(w, "tilt"), nullptr);
}

TEST(SimGripper, HallSensorsMissAHoldAtTheDiscsEdge) {
  // 6.8 cm off the plate's centre: inside the latch's 7 cm, outside the Hall sensors' 6.5 cm.
  World w(one_disc());
  touch(w, 1, {0, 0.068}, {0, 0, -0.2});
  ASSERT_NE(find(w, K::PICKUP), nullptr);
  EXPECT_EQ(w.mavs()[0].carrying, 1);
  EXPECT_FALSE(w.pad_contact(1));
  // Centred, the same touch is seen.
  World c(one_disc());
  touch(c, 1, {0, 0.03}, {0, 0, -0.2});
  ASSERT_NE(find(c, K::PICKUP), nullptr);
  EXPECT_TRUE(c.pad_contact(1));
}

TEST(SimGripper, NoContactWithTheMagnetOffAndNoneSeenInTheAir) {
  World w(one_disc());
  EXPECT_FALSE(w.pad_contact(1));
  touch(w, 1, {0, 0}, {0, 0, -0.2});
  ASSERT_NE(find(w, K::PICKUP), nullptr);
  World off(one_disc());
  MavState& m = off.mavs()[0];
  ASSERT_TRUE(off.arm(1, true));
  m.on_ground = false;
  const ObjectState& o = off.objects()[1];
  m.position += o.position + Eigen::Vector3d(0, 0, 0.02) - off.magnet_face(m);
  m.velocity = {0, 0, -0.2};
  off.command(1, thrust(kG));
  run(off, 0.5);
  EXPECT_EQ(find(off, K::PICKUP), nullptr);
  EXPECT_EQ(find(off, K::PICKUP_FAILED), nullptr) << "no attempt without the magnet";
  EXPECT_TRUE(off.pad_contact(1)) << "the plate is there all the same";
}

TEST(SimGripper, DiscLostUnderHardAcceleration) {
  // A weak grip: 12 N * exp(-0.4 mm / 1 mm) = 8.0 N against 4.9 N of weight.
  Scenario s = one_disc();
  s.gripper.holding_force_n = 12;
  s.objects.paint_min_m = s.objects.paint_max_m = 0.0004;
  World w(s);
  touch(w, 1, {0, 0}, {0, 0, -0.2});
  ASSERT_NE(find(w, K::PICKUP), nullptr);
  // A gentle climb (1 m/s^2: 5.4 N) holds ...
  w.command(1, thrust(4.0 * (kG + 1) / 3.5));
  run(w, 2);
  ASSERT_EQ(w.mavs()[0].carrying, 1);
  EXPECT_EQ(find(w, K::LOST), nullptr);
  // ... full thrust (70 N on 4 kg: 7.7 m/s^2 up, 8.75 N) tears it off.
  w.command(1, thrust(20));
  run(w, 0.5);
  const Event* lost = find(w, K::LOST);
  ASSERT_NE(lost, nullptr);
  EXPECT_EQ(lost->detail.rfind("overload", 0), 0u) << lost->detail;
  EXPECT_EQ(w.mavs()[0].carrying, -1);
  EXPECT_TRUE(w.objects()[1].falling);
  EXPECT_NEAR(w.total_mass(w.mavs()[0]), 3.5, 1e-12);
  run(w, 5);
  ASSERT_NE(find(w, K::LANDED_OBJECT), nullptr);
  EXPECT_NEAR(w.objects()[1].position.z(), 0.05, 1e-9);
}

TEST(SimGripper, LargeObjectIsNotLifted) {
  Scenario s = one_disc();
  s.objects.static_count = 0;
  s.objects.large_count = 1;
  World w(s);
  ASSERT_EQ(w.objects()[1].kind, aerie_msgs::body_state_t::KIND_LARGE_OBJECT);
  touch(w, 1, {0, 0}, {0, 0, -0.2});
  EXPECT_EQ(find(w, K::PICKUP), nullptr);
  EXPECT_NE(failed_because(w, "too_heavy"), nullptr);  // 19.6 N against at most 18 N
}

TEST(SimGripper, MovingDiscMovesUntilPickedAndFallsWhenReleased) {
  Scenario s = one_disc();
  s.objects.static_count = 0;
  s.objects.moving_count = 1;
  World w(s);
  const ObjectState& disc = w.objects()[1];
  ASSERT_TRUE(disc.moving);
  const auto hover = [](World& world) {
    ASSERT_TRUE(world.arm(1, true));
    world.command(1, thrust(kG));
    run(world, 1);
  };
  hover(w);
  const Eigen::Vector3d v = disc.velocity;
  ASSERT_GT(v.norm(), 0.2);
  // A touch at the edge fails; the disc drives on.
  touch(w, 1, {0.09, 0}, {0, 0, -0.2});
  ASSERT_NE(failed_because(w, "offset"), nullptr);
  const Eigen::Vector3d before = disc.position;
  run(w, 1);
  EXPECT_GT((disc.position - before).norm(), 0.2);
  EXPECT_TRUE(disc.moving);
  // A MAV flying along with it picks it.
  World p(s);
  hover(p);
  touch(p, 1, {0, 0}, {0, 0, -0.2});
  ASSERT_NE(find(p, K::PICKUP), nullptr);
  EXPECT_FALSE(p.objects()[1].moving);
  p.command(1, thrust(4.0 * (kG + 1) / 3.5));
  run(p, 2);
  p.set_magnet(1, false);
  EXPECT_TRUE(p.objects()[1].falling);
  run(p, 3);
  EXPECT_FALSE(p.objects()[1].falling);
  EXPECT_NEAR(p.objects()[1].position.z(), 0.05, 1e-9);
  EXPECT_FALSE(p.objects()[1].moving);
}

TEST(SimGripper, CircleOverlap) {
  EXPECT_DOUBLE_EQ(circle_overlap_fraction(0.02, 0.08, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(circle_overlap_fraction(0.02, 0.08, 0.06), 1.0);
  EXPECT_DOUBLE_EQ(circle_overlap_fraction(0.02, 0.08, 0.10), 0.0);
  EXPECT_NEAR(circle_overlap_fraction(0.02, 0.08, 0.08), 0.5, 0.03);  // about half, bent edge
  EXPECT_NEAR(circle_overlap_fraction(1, 1, 0), 1.0, 1e-12);
}

// --- the drop box --------------------------------------------------------------------------

TEST(SimDropBox, CountsWhatLandsInTheBoxAndTheZone) {
  Scenario s = one_disc();
  s.objects.static_count = 3;
  World w(s);
  const Eigen::Vector2d at[] = {{0.3, -0.2}, {3.0, 4.0}, {6.0, 0}};  // box, zone, outside
  for (int i = 0; i < 3; ++i) {
    ObjectState& o = w.objects()[static_cast<std::size_t>(i + 1)];
    o.position << at[i], 2.0;
    o.falling = true;
    o.last_carrier = i + 1;
  }
  run(w, 2);
  std::vector<const Event*> landed;
  for (const Event& e : w.events())
    if (e.kind == K::LANDED_OBJECT) landed.push_back(&e);
  ASSERT_EQ(landed.size(), 3u);
  EXPECT_EQ(landed[0]->detail, "in_box red");
  EXPECT_EQ(landed[0]->body, 1);
  EXPECT_EQ(landed[0]->other, w.objects()[1].id);
  EXPECT_EQ(landed[1]->detail, "dropping_zone green");
  EXPECT_EQ(landed[1]->body, 2);
  EXPECT_NEAR(landed[1]->value, 5.0, 1e-9);
  EXPECT_EQ(landed[2]->detail, "outside blue");
  EXPECT_TRUE(w.objects()[1].delivered);
  EXPECT_TRUE(w.objects()[2].delivered);
  EXPECT_FALSE(w.objects()[3].delivered);
}

// Challenge 1: touchdown on the moving deck, riding it, and what crashes.
Scenario with_platform() {
  Scenario s = bare({0, -28, 0});
  s.platform.enabled = true;
  s.wind = {};
  return s;
}

// The MAV put `height` over the deck's centre (plus `offset` in enu) at the deck's velocity.
void over_deck(World& w, double height, const Eigen::Vector2d& offset = Eigen::Vector2d::Zero(),
               bool moving = true) {
  MavState& m = w.mavs()[0];
  m.position = w.platform()->position + Eigen::Vector3d(offset.x(), offset.y(), height);
  m.velocity = moving ? w.platform()->velocity : Eigen::Vector3d::Zero();
  m.on_ground = false;
}

TEST(SimPlatform, SoftTouchdownOnTheMovingDeckRidesItRigidly) {
  World w(with_platform());
  over_deck(w, 0.6, {0.3, -0.2});
  ASSERT_TRUE(w.arm(1, true));
  // Sinking at about 0.5 m/s relative to the deck, carried along with it by the drag-free
  // velocity it has (the deck drives straight for the first 1.5 s).
  w.mavs()[0].velocity.z() = -0.5;
  w.command(1, thrust(kG));
  run(w, 0.6);
  const Event* landed = find(w, K::LANDED);
  ASSERT_NE(landed, nullptr);
  EXPECT_EQ(landed->detail, "platform");
  EXPECT_LT(landed->value, 0.7);
  EXPECT_EQ(find(w, K::CRASH), nullptr);
  ASSERT_TRUE(w.arm(1, false));
  const auto offset = [&] {
    const PlatformState& p = *w.platform();
    return Eigen::Vector2d(Eigen::Rotation2Dd(-p.heading) *
                           (w.mavs()[0].position.head<2>() - p.position.head<2>()));
  };
  const Eigen::Vector2d start = offset();
  const double heading0 = w.platform()->heading;
  // 30 s: round a circle's end of the figure eight; the MAV keeps its place on the deck.
  run(w, 30);
  EXPECT_LT((offset() - start).norm(), 1e-6);
  EXPECT_GT(std::abs(std::remainder(w.platform()->heading - heading0, 2 * std::numbers::pi)), 0.5);
  EXPECT_NEAR(w.mavs()[0].position.z(), 1.5 + w.scenario().mav.leg_height_m, 1e-9);
  // A point of the turning deck: the deck's velocity plus its turn rate times the offset.
  const double h1 = w.platform()->heading;
  run(w, 0.01);
  const double rate = std::remainder(w.platform()->heading - h1, 2 * std::numbers::pi) / 0.01;
  const Eigen::Vector3d r = w.mavs()[0].position - w.platform()->position;
  const Eigen::Vector3d point =
      w.platform()->velocity + Eigen::Vector3d(-rate * r.y(), rate * r.x(), 0);
  EXPECT_NEAR((w.mavs()[0].velocity - point).norm(), 0, 0.01);
  EXPECT_EQ(w.event_count(K::CRASH), 0);
}

TEST(SimPlatform, TouchingTheDeckAtRestInTheAirIsACrash) {
  // A MAV sinking onto the deck without its speed: 4.2 m/s relative, over crash_speed_mps.
  World w(with_platform());
  over_deck(w, w.scenario().mav.leg_height_m + 0.01, Eigen::Vector2d::Zero(), /*moving=*/false);
  ASSERT_TRUE(w.arm(1, true));
  w.command(1, thrust(kG - 2));
  run(w, 0.5);
  const Event* crash = find(w, K::CRASH);
  ASSERT_NE(crash, nullptr);
  EXPECT_EQ(crash->detail, "platform");
  EXPECT_NEAR(crash->value, 15 / 3.6, 0.5);
}

TEST(SimPlatform, HoveringLowInTheDecksWayHitsItsSide) {
  World w(with_platform());
  // 0.5 m over the ground, 2 m ahead of the deck on its road: the deck drives into it.
  const PlatformState p = *w.platform();
  MavState& m = w.mavs()[0];
  m.position = p.position + 2.0 * p.velocity.normalized();
  m.position.z() = 0.5 + w.scenario().mav.leg_height_m;
  m.velocity.setZero();
  m.on_ground = false;
  ASSERT_TRUE(w.arm(1, true));
  w.command(1, thrust(kG));
  run(w, 1.5);
  const Event* crash = find(w, K::CRASH);
  ASSERT_NE(crash, nullptr);
  EXPECT_EQ(crash->detail, "platform_side");
}

TEST(SimPlatform, RandomStartDependsOnTheSeed) {
  Scenario a = with_platform();
  a.platform.random_start = true;
  Scenario b = a;
  b.seed = a.seed + 1;
  const World wa(a), wb(b), wa2(a);
  EXPECT_EQ(wa.platform()->start_s, wa2.platform()->start_s);
  EXPECT_NE(wa.platform()->start_s, wb.platform()->start_s);
  EXPECT_GE(wa.platform()->start_s, 0);
  EXPECT_LT(wa.platform()->start_s, wa.figure_eight().length());
  Scenario fixed = with_platform();
  fixed.platform.start_s = 12.5;
  EXPECT_NEAR(World(fixed).platform()->s, 12.5, 1e-12);
}

}  // namespace
}  // namespace aerie::sim
