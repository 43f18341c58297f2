// Delivery: the geometry (waiting points, transit ring, zone drop points), the zone's time slots,
// and whole deliveries of MAVs that follow their navigator's reference exactly (or that
// reference as their collision avoidance adjusts it, on each other's positions), against the
// real lease server on the in-process bus (or without one).
#include "agent/delivery/delivery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "agent/control/collision_avoidance.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "semaphore/lease_server.hpp"
#include "tests/semaphore/semaphore_fixture.hpp"

namespace aerie::delivery {
namespace {

using namespace std::chrono_literals;

constexpr std::int32_t kGs = aerie_msgs::header_t::GROUND_STATION;
const Time t0 = Time{} + 50000s;

// The MBZIRC site: the box at the origin, a 10 m square dropping zone around it.
DropSite mbzirc_site() {
  aerie_msgs::arena_t a{};
  a.dropbox.x = 0;
  a.dropbox.y = 0;
  a.dropbox.z = 0;
  a.dropping_zone.num_points = 4;
  a.dropping_zone.east = {-5, 5, 5, -5};
  a.dropping_zone.north = {-5, -5, 5, 5};
  return drop_site(a);
}

TEST(DeliveryGeometry, DropSiteFromTheArena) {
  const DropSite s = mbzirc_site();
  EXPECT_EQ(s.box, Eigen::Vector3d::Zero());
  ASSERT_EQ(s.zone.size(), 4u);
  EXPECT_LT(s.zone_centre.norm(), 1e-9);
  aerie_msgs::arena_t none{};
  none.dropbox.x = 3;
  none.dropbox.y = -2;
  const DropSite n = drop_site(none);
  EXPECT_TRUE(n.zone.empty());
  EXPECT_EQ(n.zone_centre, Eigen::Vector2d(3, -2));
  aerie_msgs::arena_t bad{};
  bad.dropping_zone.num_points = 2;
  bad.dropping_zone.east = {0, 1};
  bad.dropping_zone.north = {0, 1};
  EXPECT_THROW(drop_site(bad), std::invalid_argument);
  aerie_msgs::arena_t nan{};
  nan.dropbox.x = std::nan("");
  EXPECT_THROW(drop_site(nan), std::invalid_argument);
}

TEST(DeliveryGeometry, SlotsWaitingPointsAndZonePointsAreApart) {
  const DropSite s = mbzirc_site();
  DeliveryConfig c;
  EXPECT_EQ(slot_of(1, c), 0);
  EXPECT_EQ(slot_of(3, c), 2);
  EXPECT_EQ(slot_of(4, c), 0);
  for (int k = 0; k < c.slots; ++k) {
    EXPECT_NEAR(waiting_point(s, k, c).norm(), c.wait_radius_m, 1e-9);
    const Eigen::Vector2d z = zone_drop_point(s, k, c);
    EXPECT_NEAR(z.norm(), c.zone_drop_radius_m, 1e-9);
    EXPECT_LT(z.cwiseAbs().maxCoeff(), 5.0);  // inside the zone
    for (int j = 0; j < k; ++j) {
      EXPECT_GT((waiting_point(s, k, c) - waiting_point(s, j, c)).norm(), 6.0);
      EXPECT_GT((zone_drop_point(s, k, c) - zone_drop_point(s, j, c)).norm(), 5.0);
    }
  }
  // Slot 0 looks west (first_angle_deg 180), towards the launch zone.
  EXPECT_NEAR(waiting_point(s, 0, c).x(), -c.wait_radius_m, 1e-9);
  // A drop radius reaching past the zone is pulled in.
  c.zone_drop_radius_m = 9;
  EXPECT_LT(zone_drop_point(s, 1, c).cwiseAbs().maxCoeff(), 5.0);
}

TEST(DeliveryGeometry, RoutesGoAroundTheBoxOnTheRing) {
  const DropSite s = mbzirc_site();
  const DeliveryConfig c;
  // Clear of the ring: straight.
  const auto straight = route_around_box(s, {-30, 10}, {-30, -10}, c);
  ASSERT_EQ(straight.size(), 1u);
  EXPECT_EQ(straight[0], Eigen::Vector2d(-30, -10));
  // From the far east to the west waiting point: out to the ring, around it, in.
  const Eigen::Vector2d from(30, 2), to = waiting_point(s, 0, c);
  const auto r = route_around_box(s, from, to, c);
  ASSERT_GE(r.size(), 4u);
  EXPECT_EQ(r.back(), to);
  Eigen::Vector2d prev = from;
  const double min_chord = c.transit_radius_m * std::cos(c.ring_step_deg * std::numbers::pi / 360);
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    // Every leg but the last keeps out of the ring (a chord at worst), never over the box.
    const Eigen::Vector2d a = prev, b = r[i];
    for (double f = 0; f <= 1; f += 0.01) EXPECT_GT((a + f * (b - a)).norm(), min_chord - 1e-6);
    prev = b;
  }
  // The last leg is radial: it never comes closer to the box than the waiting point.
  for (double f = 0; f <= 1; f += 0.01)
    EXPECT_GT((prev + f * (to - prev)).norm(), c.wait_radius_m - 1e-6);
}

TEST(DeliveryZoneSlots, OneSlotAtATimeWithGuards) {
  const DeliveryConfig c;  // 3 slots of 25 s, 2 s guard
  int overlaps = 0, open = 0;
  for (Duration d = 0s; d < 300s; d += 100ms) {
    const Time t = t0 + d;
    int in = 0;
    for (int k = 0; k < c.slots; ++k) {
      const auto end = zone_slot_end(t, k, c);
      if (!end) continue;
      ++in;
      EXPECT_GT(*end, t);
      EXPECT_LE(*end - t, c.zone_slot - c.zone_guard);
    }
    overlaps += in > 1;
    open += in;
  }
  EXPECT_EQ(overlaps, 0);
  EXPECT_GT(open, 2500);  // about (25 - 2) / 25 of the time some slot is open
  // Slot k begins at k zone_slot into each cycle of slots x zone_slot on the clock.
  const Time cycle_start = Time{} + 75s * 1000;
  EXPECT_FALSE(zone_slot_end(cycle_start + 1s, 0, c));  // inside the guard
  EXPECT_EQ(zone_slot_end(cycle_start + 3s, 0, c), cycle_start + 25s);
  EXPECT_EQ(zone_slot_end(cycle_start + 30s, 1, c), cycle_start + 50s);
  EXPECT_FALSE(zone_slot_end(cycle_start + 30s, 0, c));
}

TEST(DeliveryConfig, RefusesNonsense) {
  testing::TempDir dir;
  LockstepExecutor ex(t0);
  InProcessBus bus(ex);
  Signer signer(1, testing::key_for(1));
  Verifier verifier(testing::fleet_roster(3));
  LeaseClient lease(bus, ex, 1, signer, verifier);
  navigation::Navigator nav;
  DeliveryConfig c;
  c.transit_radius_m = c.wait_radius_m;
  EXPECT_THROW(Delivery(c, 1, lease, nav), std::invalid_argument);
  c = {};
  c.slots = 0;
  EXPECT_THROW(Delivery(c, 1, lease, nav), std::invalid_argument);
  c = {};
  c.zone_slot = 0s;
  EXPECT_THROW(Delivery(c, 1, lease, nav), std::invalid_argument);
  c = {};
  c.held_off = 0s;
  EXPECT_THROW(Delivery(c, 1, lease, nav), std::invalid_argument);
}

// A MAV that is exactly where its navigator's reference says (after its collision avoidance,
// when it has one), with its delivery.
struct Mav {
  Mav(Bus& bus, LockstepExecutor& ex, std::int32_t id, Eigen::Vector3d at, DeliveryConfig c)
      : id(id),
        signer(id, testing::key_for(id)),
        verifier(testing::fleet_roster(3)),
        lease(bus, ex, id, signer, verifier),
        delivery(c, id, lease, nav),
        position(at) {
    delivery.release = [this] { releases.push_back(position); };
  }
  void step(Time now, bool gs_gone) {
    nav.update(now, position, velocity);
    if (auto d = delivery.update(now, position, velocity, gs_gone)) done = d;
    navigation::Setpoint sp = nav.setpoint(now + 10ms);
    if (avoidance) sp = avoidance->adjust(now + 10ms, position, velocity, sp);
    velocity = sp.velocity;
    position = sp.position;
  }
  std::int32_t id;
  Signer signer;
  Verifier verifier;
  LeaseClient lease;
  navigation::Navigator nav;
  Delivery delivery;
  Eigen::Vector3d position, velocity = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> releases;
  std::optional<Dropped> done;
  std::optional<control::CollisionAvoidance> avoidance;
};

class DeliveryFlight : public ::testing::Test {
 protected:
  DeliveryFlight() : ex(t0), bus(ex) {}
  void start_server(Duration lease = 20s) {
    LeaseServerOptions o;
    o.database = dir.path() / "semaphore.db";
    o.lease = lease;
    server.emplace(bus, ex, gs_signer, gs_verifier, o);
  }
  Mav& add(std::int32_t id, Eigen::Vector3d at, DeliveryConfig c = {}) {
    mavs.push_back(std::make_unique<Mav>(bus, ex, id, at, c));
    return *mavs.back();
  }
  // Starts every MAV's delivery at its altitude (5, 6, 7 m by id) and flies until all are done
  // or `limit` passes; watches who is near the box and near the zone's drop points.
  void fly(Duration limit, bool gs_gone = false) {
    for (auto& m : mavs)
      m->delivery.start(ex.now(), m->position, site, 4.0 + m->id, {-30, 0, 4.0 + m->id});
    TimerHandle t = ex.every(10ms, [&] {
      int near_box = 0, in_drop = 0;
      for (auto& m : mavs) {
        m->step(ex.now(), gs_gone);
        near_box += m->position.head<2>().norm() < 2.0;
        in_drop += delivery::dropping(m->delivery.phase());
        lowest = std::min(lowest, m->position.z());
      }
      max_near_box = std::max(max_near_box, near_box);
      max_dropping = std::max(max_dropping, in_drop);
    });
    const Time end = ex.now() + limit;
    while (ex.now() < end) {
      ex.run_for(100ms);
      bool all = true;
      for (auto& m : mavs) all = all && m->done.has_value();
      if (all) break;
    }
  }

  testing::TempDir dir;
  LockstepExecutor ex;
  InProcessBus bus;
  Signer gs_signer{kGs, testing::key_for(kGs)};
  Verifier gs_verifier{testing::fleet_roster(3)};
  std::optional<LeaseServer> server;
  std::vector<std::unique_ptr<Mav>> mavs;
  DropSite site = mbzirc_site();
  int max_near_box = 0, max_dropping = 0;
  double lowest = 1e9;
};

TEST_F(DeliveryFlight, OneMavDropsIntoTheBoxUnderTheLeaseAndFreesIt) {
  start_server();
  Mav& m = add(1, {-30, 10, 5});
  fly(3min);
  ASSERT_TRUE(m.done) << name_of(m.delivery.phase());
  EXPECT_EQ(m.done->target, Target::kDropBox);
  EXPECT_EQ(m.done->fencing_token, 1);
  ASSERT_EQ(m.releases.size(), 1u);
  const DeliveryConfig c;
  EXPECT_LT(m.releases[0].head<2>().norm(), c.drop_tolerance_m);
  EXPECT_NEAR(m.releases[0].z(), c.drop_height_m, 0.35);
  EXPECT_EQ(m.lease.state(), LeaseState::kIdle);
  ex.run_for(100ms);
  EXPECT_FALSE(server->holder());
  EXPECT_EQ(server->stats().grants, 1u);
  EXPECT_EQ(server->stats().releases, 1u);
  // It ends back where it left the exploration, at its altitude.
  EXPECT_LT((m.position - Eigen::Vector3d(-30, 0, 5)).norm(), 0.35);
}

TEST_F(DeliveryFlight, ThreeMavsTakeTurnsAtTheBox) {
  start_server();
  add(1, {30, 20, 5});
  add(2, {-30, -20, 6});
  add(3, {0, 25, 7});
  fly(5min);
  for (auto& m : mavs) {
    ASSERT_TRUE(m->done) << "agent " << m->id << " " << name_of(m->delivery.phase());
    EXPECT_EQ(m->done->target, Target::kDropBox) << "agent " << m->id;
    ASSERT_EQ(m->releases.size(), 1u);
    EXPECT_LT(m->releases[0].head<2>().norm(), 0.15);
  }
  EXPECT_EQ(max_near_box, 1);  // never two over the box
  EXPECT_EQ(server->stats().grants, 3u);
  EXPECT_EQ(server->stats().refused, 0u);
}

TEST_F(DeliveryFlight, WithoutAServerTheyDropInTheZoneInTheirOwnSlots) {
  // No lease server: the requests go unanswered, the clients turn UNREACHABLE.
  add(1, {30, 20, 5});
  add(2, {-30, -20, 6});
  add(3, {0, 25, 7});
  fly(10min);
  const DeliveryConfig c;
  for (auto& m : mavs) {
    ASSERT_TRUE(m->done) << "agent " << m->id << " " << name_of(m->delivery.phase());
    EXPECT_EQ(m->done->target, Target::kDroppingZone);
    EXPECT_EQ(m->done->fencing_token, 0);
    EXPECT_EQ(m->delivery.zone_reason(), "the semaphore server does not answer");
    ASSERT_EQ(m->releases.size(), 1u);
    const Eigen::Vector2d own = zone_drop_point(site, m->delivery.slot(), c);
    EXPECT_LT((m->releases[0].head<2>() - own).norm(), c.drop_tolerance_m);
  }
  EXPECT_EQ(max_dropping, 1);  // one MAV at a time over the zone
  EXPECT_EQ(max_near_box, 0);  // nobody over the box itself
}

TEST_F(DeliveryFlight, GroundStationGoneGoesStraightToTheZone) {
  start_server();
  Mav& m = add(2, {-30, 0, 6});
  fly(5min, true);
  ASSERT_TRUE(m.done);
  EXPECT_EQ(m.done->target, Target::kDroppingZone);
  EXPECT_EQ(m.delivery.zone_reason(), "no ground station");
  EXPECT_EQ(server->stats().requests, 0u);
}

TEST_F(DeliveryFlight, ALeaseTooShortForTheDropIsNeverFlownAndTheZoneTakesOver) {
  start_server(8s);  // 6 s believed: the box leg takes longer
  DeliveryConfig c;
  c.grant_timeout = 30s;
  Mav& m = add(1, {-30, 0, 5}, c);
  fly(5min);
  ASSERT_TRUE(m.done);
  EXPECT_EQ(m.done->target, Target::kDroppingZone);
  EXPECT_EQ(m.delivery.zone_reason(), "no grant within 30 s");
  EXPECT_GE(server->stats().grants, 2u);  // granted, found too short, asked again
  EXPECT_EQ(max_near_box, 0);
}

TEST_F(DeliveryFlight, StoppingWithdrawsTheRequest) {
  start_server();
  // Both start at their waiting points: agent 1 asks first and gets the box, agent 2 queues.
  const DeliveryConfig c;
  const Eigen::Vector2d w1 = waiting_point(site, 0, c), w2 = waiting_point(site, 1, c);
  Mav& a = add(1, {w1.x(), w1.y(), 5});
  Mav& b = add(2, {w2.x(), w2.y(), 6});
  for (auto& m : mavs) m->delivery.start(ex.now(), m->position, site, m->position.z(), {-30, 0, 5});
  TimerHandle t = ex.every(10ms, [&] {
    for (auto& m : mavs) m->step(ex.now(), false);
  });
  while (!(a.delivery.phase() == Phase::kApproach && b.delivery.phase() == Phase::kWaiting) &&
         ex.now() < t0 + 2min)
    ex.run_for(10ms);
  ASSERT_EQ(a.lease.state(), LeaseState::kHolding);
  ASSERT_EQ(b.lease.state(), LeaseState::kQueued);
  b.delivery.stop();
  a.delivery.stop();
  EXPECT_EQ(b.delivery.phase(), Phase::kIdle);
  ex.run_for(100ms);
  EXPECT_FALSE(server->holder());
  EXPECT_TRUE(server->queue().empty());
}

// Three MAVs that keep apart by collision avoidance alone (each sees the others' positions at
// 5 Hz, as odometry), starting their deliveries a few seconds apart from all around the box and
// going back to where they came from: every one of them gets back to exploring. (Two MAVs whose
// ring waypoints lay within each other's avoidance distance, one on its way along the ring and
// the other coming out of its waiting point or along the ring towards it, held each other off
// them for good.)
TEST_F(DeliveryFlight, MavsAvoidingEachOtherAllGetBackToExploring) {
  start_server();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), radius(12, 35),
      delay(0, 15);
  for (int round = 0; round < 12; ++round) {
    mavs.clear();
    std::vector<Eigen::Vector3d> from;
    std::vector<Time> start_at;
    for (int id = 1; id <= 3; ++id) {
      const double a = angle(rng), r = radius(rng);
      from.emplace_back(r * std::cos(a), r * std::sin(a), 4.0 + id);
      start_at.push_back(ex.now() + from_seconds(delay(rng)));
      add(id, from.back()).avoidance.emplace();
    }
    bool started[3] = {false, false, false};
    double closest = 1e9;
    TimerHandle odometry = ex.every(200ms, [&] {
      for (auto& m : mavs)
        for (auto& o : mavs)
          if (o->id != m->id) m->avoidance->observe(o->id, ex.now(), o->position, o->velocity);
    });
    TimerHandle t = ex.every(10ms, [&] {
      for (std::size_t i = 0; i < mavs.size(); ++i) {
        Mav& m = *mavs[i];
        if (!started[i] && ex.now() >= start_at[i]) {
          m.delivery.start(ex.now(), m.position, site, m.position.z(), from[i]);
          started[i] = true;
        }
        if (started[i] && !m.done) m.step(ex.now(), false);
        for (std::size_t j = 0; j < i; ++j)
          closest = std::min(closest, (mavs[j]->position - m.position).head<2>().norm());
      }
    });
    const Time end = ex.now() + 6min;
    bool all = false;
    while (!all && ex.now() < end) {
      ex.run_for(1s);
      all = true;
      for (auto& m : mavs) all = all && m->done.has_value();
    }
    for (auto& m : mavs) {
      ASSERT_TRUE(m->done) << "round " << round << ": agent " << m->id << " stays in "
                           << name_of(m->delivery.phase()) << " at (" << m->position.x() << ", "
                           << m->position.y() << ")";
      EXPECT_EQ(m->releases.size(), 1u);
      EXPECT_LT((m->position - from[static_cast<std::size_t>(m->id - 1)]).norm(), 0.35);
    }
    EXPECT_GT(closest, control::AvoidanceConfig{}.min_distance) << "round " << round;
  }
}

}  // namespace
}  // namespace aerie::delivery
