// Collision avoidance: the reference filter on its own (ideal point masses), then 100 seeded
// encounters in lockstep SIL: every MAV with its own estimator + controller + avoidance on its
// own SimHal in one world, odometry (the estimates) exchanged at 5 Hz, truth measured.
#include "agent/control/collision_avoidance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "sim/lockstep_rig.hpp"
#include "tests/agent/flight_rig.hpp"

namespace aerie::control {
namespace {

using namespace std::chrono_literals;
using testing::Flyer;
using testing::RampTrajectory;

navigation::Setpoint at(const Eigen::Vector3d& p, const Eigen::Vector3d& v = {0, 0, 0}) {
  navigation::Setpoint sp;
  sp.position = p;
  sp.velocity = v;
  return sp;
}

TEST(CollisionAvoidance, UnchangedWhenNothingIsNearAndObstaclesTimeOut) {
  CollisionAvoidance ca;
  const Time t0{};
  const navigation::Setpoint ref = at({1, 2, 3}, {1, 0, 0});
  navigation::Setpoint out = ca.adjust(t0, {1, 2, 3}, {1, 0, 0}, ref);
  EXPECT_EQ(out.position, ref.position);
  EXPECT_FALSE(ca.active());
  EXPECT_TRUE(std::isinf(ca.nearest(t0, {0, 0, 0})));
  // Far away and moving away: still unchanged.
  ca.observe(2, t0, {40, 2, 3}, {1, 0, 0});
  out = ca.adjust(t0 + 10ms, {1, 2, 3}, {1, 0, 0}, ref);
  EXPECT_EQ(out.position, ref.position);
  EXPECT_FALSE(ca.active());
  EXPECT_NEAR(ca.nearest(t0 + 1s, {1, 2, 3}), 40.0, 1e-9);  // extrapolated at 1 m/s
  // Right ahead and approaching: active.
  ca.observe(3, t0 + 20ms, {5, 2, 3}, {-1, 0, 0});
  out = ca.adjust(t0 + 30ms, {1, 2, 3}, {1, 0, 0}, ref);
  EXPECT_TRUE(ca.active());
  // Timed out after 1 s without news (the offset then decays back to zero).
  for (int k = 0; k < 1000; ++k) out = ca.adjust(t0 + 2s + k * 10ms, {1, 2, 3}, {1, 0, 0}, ref);
  EXPECT_FALSE(ca.active());
  EXPECT_EQ(out.position, ref.position);
  EXPECT_TRUE(std::isinf(ca.nearest(t0 + 12s, {1, 2, 3})));
}

// Ideal tracking (the MAV is where its adjusted reference is), 100 Hz, odometry at 5 Hz.
struct PointMass {
  Eigen::Vector3d start, goal;
  double speed;
  bool avoids = true;  // false: flies straight, ignoring everybody
  CollisionAvoidance ca;
  Eigen::Vector3d p, v = Eigen::Vector3d::Zero();
  Eigen::Vector3d min_p = Eigen::Vector3d::Constant(1e9), max_p = -min_p;
};

double fly_points(std::vector<PointMass>& m, double t_end) {
  for (PointMass& a : m) a.p = a.start;
  double min_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k * 0.01 < t_end; ++k) {
    const Time now = Time{} + k * 10ms;
    if (k % 20 == 0)
      for (std::size_t i = 0; i < m.size(); ++i)
        for (std::size_t j = 0; j < m.size(); ++j)
          if (i != j) m[j].ca.observe(static_cast<int>(i), now, m[i].p, m[i].v);
    for (PointMass& a : m) {
      // The navigator's reference: the straight line to the goal at the MAV's speed.
      const Eigen::Vector3d line = a.goal - a.start;
      const double s = std::min(a.speed * k * 0.01, line.norm());
      const Eigen::Vector3d vr =
          s < line.norm() ? Eigen::Vector3d(line.normalized() * a.speed) : Eigen::Vector3d::Zero();
      const navigation::Setpoint ref = at(a.start + line.normalized() * s, vr);
      const navigation::Setpoint out = a.avoids ? a.ca.adjust(now, a.p, a.v, ref) : ref;
      // Ideal tracking: the MAV is where its (adjusted) reference is.
      a.v = out.velocity;
      a.p = out.position;
      a.min_p = a.min_p.cwiseMin(a.p);
      a.max_p = a.max_p.cwiseMax(a.p);
    }
    for (std::size_t i = 0; i < m.size(); ++i)
      for (std::size_t j = i + 1; j < m.size(); ++j)
        min_d = std::min(min_d, (m[i].p - m[j].p).norm());
  }
  return min_d;
}

TEST(CollisionAvoidance, SymmetricHeadOnPassesOnTheRightWithoutDeadlock) {
  std::vector<PointMass> m(2);
  m[0].start = {-10, 0, 3};
  m[0].goal = {10, 0, 3};
  m[1].start = {10, 0, 3};
  m[1].goal = {-10, 0, 3};
  m[0].speed = m[1].speed = 2.0;
  const double min_d = fly_points(m, 20);
  std::printf("ideal head-on: min distance %.3f m, MAV 1 swerved to y %.2f, MAV 2 to y %.2f m\n",
              min_d, m[0].min_p.y(), m[1].max_p.y());
  EXPECT_GE(min_d, 2.0);
  // Each swerved to its own right: MAV 1 (flying east) south, MAV 2 (flying west) north.
  EXPECT_LT(m[0].min_p.y(), -0.5);
  EXPECT_GT(m[1].max_p.y(), 0.5);
  EXPECT_LT(m[0].max_p.y(), 0.05);
  EXPECT_GT(m[1].min_p.y(), -0.05);
  EXPECT_LT((m[0].p - m[0].goal).norm(), 0.1);
  EXPECT_LT((m[1].p - m[1].goal).norm(), 0.1);
}

TEST(CollisionAvoidance, GivesWayAloneToAMavThatDoesNotAvoid) {
  for (const double angle : {0.0, M_PI / 2, 3 * M_PI / 4}) {
    std::vector<PointMass> m(2);
    m[0].start = {-10, 0, 3};
    m[0].goal = {10, 0, 3};
    m[1].start = Eigen::Vector3d(10 * std::cos(angle), 10 * std::sin(angle), 3);
    m[1].goal = -m[1].start + Eigen::Vector3d(0, 0, 6);
    m[0].speed = m[1].speed = 2.0;
    m[1].avoids = false;
    const double min_d = fly_points(m, 25);
    std::printf("ideal, other MAV not avoiding, %.0f deg: min distance %.3f m\n",
                angle * 180 / M_PI, min_d);
    EXPECT_GE(min_d, 2.0) << angle;
    EXPECT_LT((m[0].p - m[0].goal).norm(), 0.1);
  }
}

// ---------------------------------------------------------------------------------------------

struct Encounter {
  std::string kind;
  std::vector<Eigen::Vector3d> start, goal;  // [enu] start on the ground (z 0), goal at altitude
  std::vector<double> speed;
};

constexpr double kAltitude = 3.0;

Encounter make_encounter(int index, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  // AERIE_ENCOUNTERS_FAST=1: a stress variant at 2.5..4 m/s (closing up to 8 m/s).
  const bool fast = std::getenv("AERIE_ENCOUNTERS_FAST") != nullptr;
  std::uniform_real_distribution<double> speed(fast ? 2.5 : 1.5, fast ? 4.0 : 2.5);
  Encounter e;
  const int kind = index % 4;
  const double half = 11;  // [m]
  auto add = [&](Eigen::Vector2d s, Eigen::Vector2d g, double v) {
    e.start.emplace_back(s.x(), s.y(), 0);
    e.goal.emplace_back(g.x(), g.y(), kAltitude);
    e.speed.push_back(v);
  };
  const double rot = M_PI * u(rng);  // the whole encounter at a random heading
  if (kind == 0) {
    e.kind = "head-on";
    // Every other head-on is exactly symmetric (same speed, same line): the deadlock case.
    const bool symmetric = (index / 4) % 2 == 0;
    const double off = symmetric ? 0 : 0.8 * u(rng);
    const double v = speed(rng);
    add({-half, 0}, {half, 0}, v);
    add({half, off}, {-half, off}, symmetric ? v : speed(rng));
  } else if (kind == 1) {
    e.kind = "crossing";
    const double v = speed(rng);
    add({-half, 0}, {half, 0}, v);
    // Reaches the crossing point within about +-1 s of the first.
    const double angle = M_PI / 2 + 0.6 * u(rng);
    const double lead = half + 2.0 * u(rng);
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    add(-d * lead, d * half, v);
  } else if (kind == 2) {
    e.kind = "overtaking";
    const double off = 0.6 * u(rng);
    add({-half, 0}, {half, 0}, fast ? 4.0 : 2.5);
    add({-half + 6, off}, {half - 5, off}, 0.8 + 0.3 * u(rng));
  } else {
    e.kind = "three-way";
    const double r = half, phase = M_PI * u(rng);
    const double v = speed(rng);
    for (int i = 0; i < 3; ++i) {
      const double a = phase + 2 * M_PI * i / 3 + 0.1 * u(rng);
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      add(d * r, -d * r, (index / 4) % 2 == 0 ? v : speed(rng));
    }
  }
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(rot).toRotationMatrix();
  for (std::size_t i = 0; i < e.start.size(); ++i) {
    e.start[i].head<2>() = R * e.start[i].head<2>();
    e.goal[i].head<2>() = R * e.goal[i].head<2>();
  }
  return e;
}

struct Outcome {
  double min_separation = std::numeric_limits<double>::infinity();  // [m] truth, in flight
  int collisions = 0, crashes = 0;
  bool all_reached = true;
  double worst_reach_s = 0;       // [s] after the nominal arrival
  double max_estimate_error = 0;  // [m]
  long avoidance_steps = 0;
  double nominal_separation = std::numeric_limits<double>::infinity();  // [m] references alone
};

Outcome fly(const Encounter& enc, std::uint64_t seed) {
  sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.seed = seed;
  s.objects.enabled = false;
  s.mavs.clear();
  for (std::size_t i = 0; i < enc.start.size(); ++i)
    s.mavs.push_back(sim::MavStart{static_cast<int>(i) + 1, enc.start[i], 0});
  LockstepExecutor ex;
  InProcessBus bus(ex);
  sim::LockstepRig rig(std::move(s), ex, bus);
  const Time t0 = ex.now();
  const std::size_t n = enc.start.size();
  std::vector<std::unique_ptr<Flyer>> flyers;
  std::vector<RampTrajectory> traj;
  constexpr double kGround = 6.0;  // [s] on the ground: RTK FIXED after ~3 s of corrections
  for (std::size_t i = 0; i < n; ++i) {
    flyers.push_back(std::make_unique<Flyer>(rig.hal(static_cast<int>(i) + 1), ex,
                                             rig.world().frame(), ControllerConfig{},
                                             AvoidanceConfig{}));
    const Eigen::Vector3d g0 = rig.world().mavs()[i].position;
    const Eigen::Vector3d up(g0.x(), g0.y(), kAltitude);
    traj.emplace_back(std::vector<Eigen::Vector3d>{g0, up, enc.goal[i]},
                      std::vector<double>{1.5, enc.speed[i]}, 3.0, kGround + 0.5);
  }
  Outcome out;
  // Odometry exchange at 5 Hz: what the bus carries (each MAV's estimate).
  auto exchange = ex.every(200ms, [&] {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& e = flyers[i]->node().latest();
      if (!e) continue;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && flyers[j]->avoidance())
          flyers[j]->avoidance()->observe(static_cast<int>(i) + 1, e->stamp, e->position,
                                          e->velocity);
    }
  });
  std::vector<double> reached(n, -1);
  auto monitor = ex.every(10ms, [&] {
    const double t = to_seconds(ex.now() - t0);
    const auto& m = rig.world().mavs();
    for (std::size_t i = 0; i < n; ++i) {
      if (t > kGround + 1)
        for (std::size_t j = i + 1; j < n; ++j)
          out.min_separation = std::min(out.min_separation, (m[i].position - m[j].position).norm());
      if (reached[i] < 0 && (m[i].position - enc.goal[i]).norm() < 0.3 &&
          m[i].velocity.norm() < 0.3)
        reached[i] = t;
      if (const auto& e = flyers[i]->node().latest(); e && t > kGround)
        out.max_estimate_error =
            std::max(out.max_estimate_error, (e->position - m[i].position).norm());
    }
  });
  ex.run_for(from_seconds(kGround));
  for (std::size_t i = 0; i < n; ++i)
    flyers[i]->take_off([&traj, i, t0](Time t) { return traj[i].at(to_seconds(t - t0)); });
  double t_nominal = 0;
  for (const RampTrajectory& tr : traj) t_nominal = std::max(t_nominal, tr.end());
  // Without avoidance, perfect tracking of the references would come this close.
  for (double t = kGround + 1; t <= t_nominal; t += 0.01)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        out.nominal_separation = std::min(out.nominal_separation,
                                          (traj[i].at(t).position - traj[j].at(t).position).norm());
  constexpr double kTimeout = 12.0;  // [s] after the last nominal arrival
  // Until every MAV is at its goal (and 1 s more), or the timeout.
  ex.run_for(from_seconds(t_nominal - kGround));
  for (double t = t_nominal; t < t_nominal + kTimeout; t += 1.0) {
    if (std::all_of(reached.begin(), reached.end(), [&](double r) { return r >= 0 && r < t - 1; }))
      break;
    ex.run_for(1s);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (reached[i] < 0)
      out.all_reached = false;
    else
      out.worst_reach_s = std::max(out.worst_reach_s, reached[i] - traj[i].end());
    out.avoidance_steps += flyers[i]->avoidance_steps;
  }
  for (const sim::Event& ev : rig.world().events()) {
    out.collisions += ev.kind == aerie_msgs::sim_event_kind_t::COLLISION;
    out.crashes += ev.kind == aerie_msgs::sim_event_kind_t::CRASH;
  }
  return out;
}

TEST(CollisionAvoidance, HundredSeededEncountersKeepTwoMetres) {
  const auto wall0 = std::chrono::steady_clock::now();
  // AERIE_ENCOUNTERS_SEED: another set of 100 (default 2026).
  const char* seed_env = std::getenv("AERIE_ENCOUNTERS_SEED");
  const std::uint64_t set_seed = seed_env ? std::strtoull(seed_env, nullptr, 10) : 2026;
  std::mt19937_64 rng(set_seed);
  double min_all = std::numeric_limits<double>::infinity(), worst_reach = 0, worst_est = 0;
  int worst_index = -1, collisions = 0, crashes = 0, unreached = 0, conflicts = 0;
  double nominal_min = std::numeric_limits<double>::infinity();
  std::string worst_kind;
  std::vector<double> per_kind_min(4, std::numeric_limits<double>::infinity());
  for (int i = 0; i < 100; ++i) {
    const Encounter enc = make_encounter(i, rng);
    const Outcome o = fly(enc, set_seed * 1000 + static_cast<std::uint64_t>(i));
    if (o.min_separation < min_all) {
      min_all = o.min_separation;
      worst_index = i;
      worst_kind = enc.kind;
    }
    per_kind_min[static_cast<std::size_t>(i % 4)] =
        std::min(per_kind_min[static_cast<std::size_t>(i % 4)], o.min_separation);
    worst_reach = std::max(worst_reach, o.worst_reach_s);
    worst_est = std::max(worst_est, o.max_estimate_error);
    collisions += o.collisions;
    crashes += o.crashes;
    unreached += !o.all_reached;
    conflicts += o.nominal_separation < 2.0;
    nominal_min = std::min(nominal_min, o.nominal_separation);
    EXPECT_GE(o.min_separation, 2.0) << "encounter " << i << " (" << enc.kind << ")";
    EXPECT_TRUE(o.all_reached) << "encounter " << i << " (" << enc.kind << ")";
    EXPECT_EQ(o.avoidance_steps > 0, true) << "encounter " << i << " never avoided";
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf(
      "100 encounters: min true separation %.3f m (worst: #%d %s); per kind min: head-on %.3f, "
      "crossing %.3f, overtaking %.3f, three-way %.3f m; simulator collisions %d, crashes %d; "
      "encounters with a MAV not at its goal %d; worst arrival %.2f s after nominal; max "
      "estimate error %.3f m; wall %.1f s\n",
      min_all, worst_index, worst_kind.c_str(), per_kind_min[0], per_kind_min[1], per_kind_min[2],
      per_kind_min[3], collisions, crashes, unreached, worst_reach, worst_est, wall);
  std::printf(
      "without avoidance %d of 100 encounters would come closer than 2 m (references alone, "
      "min %.3f m)\n",
      conflicts, nominal_min);
  RecordProperty("min_separation_m", std::to_string(min_all));
  RecordProperty("worst_encounter", std::to_string(worst_index) + " " + worst_kind);
  RecordProperty("worst_arrival_delay_s", std::to_string(worst_reach));
  EXPECT_GE(min_all, 2.0);
  EXPECT_EQ(collisions, 0);
  EXPECT_EQ(crashes, 0);
  EXPECT_EQ(unreached, 0);
  EXPECT_GE(conflicts, 80);  // the encounters are real conflicts
}

}  // namespace
}  // namespace aerie::control
