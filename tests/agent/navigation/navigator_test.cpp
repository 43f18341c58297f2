// The waypoint navigator: ramp timing against MBZIRC.md's formula and the planner's flight-time
// model, kinematic limits, continuity, waiting for a lagging MAV, resume, take-off, landing.
#include "agent/navigation/navigator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "coverage/flight_time.hpp"

namespace aerie::navigation {
namespace {

using namespace std::chrono_literals;
using Eigen::Vector3d;

const Time kT0 = from_utime(1'700'000'000'000'000);

// MBZIRC.md, "Control", written out independently of the navigator and of coverage.
double ramp_time(double d, double v, double a) {
  const double t_acc = v / a;
  const double d_acc = v * t_acc / 2;
  return d < 2 * d_acc ? 2 * std::sqrt(d / a) : 2 * t_acc + (d - 2 * d_acc) / v;
}

// Flies with a perfect tracker (the estimate is the reference) at `step` until done() or
// `limit`; calls `each` with every reference. Returns the time done() became true (or limit).
Time fly_perfect(Navigator& nav, Time from, Duration step, Duration limit,
                 const std::function<void(const Setpoint&)>& each = {}) {
  Time t = from;
  for (; t <= from + limit; t += step) {
    const Setpoint sp = nav.setpoint(t);
    if (each) each(sp);
    nav.update(t, sp.position, sp.velocity);
    if (nav.done()) return t;
  }
  return t;
}

std::vector<PathWaypoint> lawnmower(double z, double speed = 0) {
  // 5 sweeps 20 m long, 4 m apart, joined by 4 m steps: long and short (triangle) legs.
  std::vector<PathWaypoint> p;
  for (int i = 0; i < 5; ++i) {
    const double y = 4.0 * i;
    const double x0 = i % 2 == 0 ? 0.0 : 20.0, x1 = 20.0 - x0;
    p.push_back({Vector3d(x0, y, z), std::numeric_limits<double>::quiet_NaN(), speed});
    p.push_back({Vector3d(x1, y, z), std::numeric_limits<double>::quiet_NaN(), speed});
  }
  return p;
}

TEST(Navigator, RampTimeMatchesFormulaForShortAndLongSegments) {
  const NavigatorConfig cfg;  // 2 m/s, 4 m/s^2: triangle below 1 m
  for (double d : {0.05, 0.4, 0.99, 1.0, 1.01, 3.0, 25.0}) {
    SCOPED_TRACE("d = " + std::to_string(d));
    Navigator nav(cfg);
    const Vector3d from(1, 2, 5), to = from + d * Vector3d(0.6, 0.8, 0);
    nav.go_to(kT0, from, to);
    const double T = ramp_time(d, cfg.speed, cfg.acceleration);
    const Time end = kT0 + from_seconds(T);
    // The plan: still moving just before T, at rest on the target from T.
    EXPECT_GT((nav.setpoint(end - 2ms).position - to).norm(), 0);
    EXPECT_LT((nav.setpoint(end).position - to).norm(), 1e-9);
    EXPECT_LT(nav.setpoint(end).velocity.norm(), 1e-7);  // `end` is truncated to whole ns
    // Peak speed: the cruise limit, or sqrt(d a) for a triangle.
    const double peak = nav.setpoint(kT0 + from_seconds(T / 2)).velocity.norm();
    EXPECT_NEAR(peak, std::min(cfg.speed, std::sqrt(d * cfg.acceleration)), 1e-7);
    // Flown with a perfect tracker: done at the first update at or after T.
    const Time done = fly_perfect(nav, kT0, 1ms, 60s);
    EXPECT_TRUE(nav.done());
    EXPECT_NEAR(to_seconds(done - kT0), T, 1.5e-3);
  }
}

TEST(Navigator, LawnmowerFlightTimeEqualsThePlannersModel) {
  for (double speed : {0.0, 1.5}) {
    SCOPED_TRACE("waypoint speed " + std::to_string(speed));
    const auto path = lawnmower(5.0, speed);
    std::vector<Eigen::Vector2d> flat;
    for (const auto& w : path) flat.push_back(w.position.head<2>());
    const coverage::Kinematics k{speed > 0 ? speed : 2.0, 4.0};
    const double predicted = coverage::path_time(flat, k);

    Navigator nav;
    nav.fly_path(kT0, path.front().position, path);
    EXPECT_EQ(nav.waypoint_count(), path.size());
    // The plan at the start already says when it ends ...
    const Time end = kT0 + from_seconds(predicted);
    EXPECT_LT((nav.setpoint(end).position - path.back().position).norm(), 1e-6);
    EXPECT_GT((nav.setpoint(end - 5ms).position - path.back().position).norm(), 1e-6);
    // ... and flying it takes that long.
    const Time done = fly_perfect(nav, kT0, 10ms, 600s);
    ASSERT_TRUE(nav.done());
    EXPECT_NEAR(to_seconds(done - kT0), predicted, 0.011);
    EXPECT_EQ(nav.waypoint_index(), path.size());
  }
}

TEST(Navigator, LimitsHoldAndReferenceIsContinuousAndConsistent) {
  NavigatorConfig cfg;
  cfg.speed = 3.0;
  cfg.acceleration = 2.5;
  Navigator nav(cfg);
  auto path = lawnmower(6.0);
  path[3].speed = 1.0;
  path.insert(path.begin() + 5, PathWaypoint{path[4].position + Vector3d(0.3, 0, 0)});
  nav.fly_path(kT0, Vector3d(-2, -1, 4), path);
  bool first = true;
  Setpoint prev;
  double max_v = 0, max_a = 0, max_jump = 0, max_dv_err = 0;
  const Duration step = 1ms;
  fly_perfect(nav, kT0, step, 600s, [&](const Setpoint& sp) {
    max_v = std::max(max_v, sp.velocity.norm());
    max_a = std::max(max_a, sp.acceleration.norm());
    if (!first) {
      const double h = to_seconds(step);
      max_jump = std::max(max_jump, (sp.position - prev.position).norm());
      // Position integrates velocity (trapezoid rule), velocity integrates acceleration.
      const Vector3d mid_v = (sp.velocity + prev.velocity) / 2;
      max_dv_err = std::max(max_dv_err, ((sp.position - prev.position) / h - mid_v).norm());
    }
    prev = sp;
    first = false;
  });
  ASSERT_TRUE(nav.done());
  EXPECT_LE(max_v, cfg.speed + 1e-9);
  EXPECT_NEAR(max_v, cfg.speed, 1e-6);
  EXPECT_LE(max_a, cfg.acceleration + 1e-9);
  EXPECT_LE(max_jump, cfg.speed * 1e-3 + 1e-9);  // no jumps at the segment switches
  EXPECT_LT(max_dv_err, 5e-3);
}

TEST(Navigator, WaypointSpeedIsALimitBelowTheConfigs) {
  Navigator nav;
  std::vector<PathWaypoint> path = {{Vector3d(10, 0, 5), 0, 1.0}, {Vector3d(20, 0, 5), 0, 9.0}};
  nav.fly_path(kT0, Vector3d(0, 0, 5), path);
  EXPECT_NEAR(nav.setpoint(kT0 + 5s).velocity.norm(), 1.0, 1e-9);
  const double t1 = ramp_time(10, 1.0, 4.0);
  EXPECT_NEAR(nav.setpoint(kT0 + from_seconds(t1 + 2.5)).velocity.norm(), 2.0, 1e-9);
}

TEST(Navigator, ReferenceWaitsForALaggingMav) {
  Navigator nav;
  const std::vector<PathWaypoint> path = {{Vector3d(10, 0, 5)}, {Vector3d(10, 10, 5)}};
  const Vector3d start(0, 0, 5);
  nav.fly_path(kT0, start, path);
  const double t1 = ramp_time(10, 2, 4);
  // The MAV is held back at 7 m (wind): 3 m short, beyond pass_radius.
  Time t = kT0;
  for (; t < kT0 + from_seconds(t1 + 10); t += 10ms) {
    const Setpoint sp = nav.setpoint(t);
    const Vector3d p = sp.position.x() < 7 ? sp.position : Vector3d(7, 0, 5);
    nav.update(t, p, Vector3d::Zero());
  }
  const Time now = t - 10ms;
  EXPECT_EQ(nav.waypoint_index(), 0u);
  EXPECT_FALSE(nav.done());
  const Setpoint held = nav.setpoint(now);
  EXPECT_LT((held.position - path[0].position).norm(), 1e-12);
  EXPECT_LT(held.velocity.norm(), 1e-12);
  EXPECT_LT(held.acceleration.norm(), 1e-12);
  // The horizon assumes arrival now: it goes on from the waypoint with the ramp.
  const auto h = nav.horizon(now, 100ms, 20);
  ASSERT_EQ(h.size(), 20u);
  EXPECT_EQ(h[0].stamp, now);
  EXPECT_LT((h[0].position - path[0].position).norm(), 1e-12);
  EXPECT_NEAR(h[5].position.y(), 4.0 * 0.5 * 0.5 / 2, 1e-9);
  // The MAV arrives 2 s later: the next segment starts then, from the waypoint.
  const Time arrival = now + 2s;
  nav.update(now + 1s, Vector3d(8.5, 0, 5), Vector3d(1, 0, 0));
  EXPECT_LT((nav.setpoint(now + 1s).position - path[0].position).norm(), 1e-12);
  nav.update(arrival, Vector3d(9.7, 0, 5), Vector3d(0.2, 0, 0));
  EXPECT_EQ(nav.waypoint_index(), 1u);
  EXPECT_LT((nav.setpoint(arrival).position - path[0].position).norm(), 1e-12);
  EXPECT_NEAR(nav.setpoint(arrival + 500ms).position.y(), 0.5, 1e-9);
  EXPECT_NEAR(nav.setpoint(arrival + 500ms).velocity.y(), 2.0, 1e-9);
}

TEST(Navigator, HorizonIsWhatIsFlownWhenArrivalsAreOnTime) {
  Navigator nav;
  auto path = lawnmower(5.0);
  nav.fly_path(kT0, Vector3d(0, -1, 5), path);
  // Predict the whole flight at the start; fly it with a perfect tracker; compare.
  const auto predicted = nav.horizon(kT0, 100ms, 1200);
  std::vector<Setpoint> flown;
  fly_perfect(nav, kT0, 100ms, 119900ms, [&](const Setpoint& sp) { flown.push_back(sp); });
  ASSERT_GT(flown.size(), 600u);
  ASSERT_LT(flown.size(), predicted.size());
  for (std::size_t i = 0; i < flown.size(); ++i) {
    ASSERT_EQ(flown[i].stamp, predicted[i].stamp);
    ASSERT_LT((flown[i].position - predicted[i].position).norm(), 1e-9) << i;
    ASSERT_LT((flown[i].velocity - predicted[i].velocity).norm(), 1e-9) << i;
  }
  for (std::size_t i = flown.size(); i < predicted.size(); ++i)
    ASSERT_LT((predicted[i].position - path.back().position).norm(), 1e-9) << i;
  // A 2 s MPC horizon mid-flight crosses into later segments (the 4 m steps last 2.5 s).
  Navigator nav2;
  nav2.fly_path(kT0, path.front().position, path);
  const Time t1 = kT0 + from_seconds(ramp_time(20, 2, 4));
  fly_perfect(nav2, kT0, 10ms, t1 - kT0 - 500ms);
  const auto h = nav2.horizon(t1 - 500ms, 100ms, 20);
  EXPECT_NEAR(h[0].position.x(), 20 - 4.0 * 0.25 / 2, 1e-9);
  EXPECT_GT(h[19].position.y(), 1.0);  // 1.5 s into the step leg
  EXPECT_THROW(nav2.horizon(kT0, 0ms, 3), std::invalid_argument);
  EXPECT_THROW(nav2.horizon(kT0, 10ms, -1), std::invalid_argument);
}

TEST(Navigator, ResumeContinuesAtTheRememberedWaypoint) {
  for (bool by_go_to : {false, true}) {
    SCOPED_TRACE(by_go_to ? "interrupted by go_to" : "interrupted by hold");
    Navigator nav;
    const auto path = lawnmower(5.0);
    nav.fly_path(kT0, path.front().position, path);
    Time t = kT0;
    while (nav.waypoint_index() < 3) {
      t += 10ms;
      const Setpoint sp = nav.setpoint(t);
      nav.update(t, sp.position, sp.velocity);
    }
    t += 1500ms;  // mid-way to waypoint 3
    const Vector3d here = nav.setpoint(t).position;
    if (by_go_to) {
      const Vector3d object = here + Vector3d(1, 1, -2);
      nav.go_to(t, here, object);
      EXPECT_EQ(nav.phase(), Phase::kGoTo);
      t = fly_perfect(nav, t, 10ms, 60s);
      EXPECT_TRUE(nav.done());
    } else {
      nav.hold(t, here);
      EXPECT_EQ(nav.phase(), Phase::kHold);
      EXPECT_FALSE(nav.done());
      fly_perfect(nav, t, 10ms, 30s);
      t += 30s;
      EXPECT_FALSE(nav.done());
      EXPECT_LT((nav.setpoint(t).position - here).norm(), 1e-12);
    }
    EXPECT_EQ(nav.waypoint_index(), 3u);
    const Vector3d from = nav.setpoint(t).position;
    nav.resume(t, from);
    EXPECT_EQ(nav.phase(), Phase::kPath);
    EXPECT_EQ(nav.waypoint_index(), 3u);
    EXPECT_FALSE(nav.done());
    // The segment restarts from here to waypoint 3, then the rest of the path.
    const double d = (path[3].position - from).norm();
    const Time at3 = t + from_seconds(ramp_time(d, 2, 4));
    EXPECT_LT((nav.setpoint(at3).position - path[3].position).norm(), 1e-9);
    double rest = 0;
    for (std::size_t i = 4; i < path.size(); ++i)
      rest += ramp_time((path[i].position - path[i - 1].position).norm(), 2, 4);
    const Time done = fly_perfect(nav, t, 10ms, 600s);
    ASSERT_TRUE(nav.done());
    EXPECT_NEAR(to_seconds(done - at3), rest, 0.011);
    EXPECT_EQ(nav.waypoint_index(), path.size());
  }
  Navigator fresh;
  fresh.hold(kT0, Vector3d(1, 2, 3));
  fresh.resume(kT0 + 1s, Vector3d(1, 2, 3));  // no path: no-op
  EXPECT_EQ(fresh.phase(), Phase::kHold);
}

TEST(Navigator, TakeoffClimbsVerticallyWithTheRamp) {
  Navigator nav;
  const Vector3d ground(3, 4, 0.1);
  nav.takeoff(kT0, ground, 5.0, 0.7);
  EXPECT_EQ(nav.phase(), Phase::kTakeoff);
  double max_vz = 0;
  const Time done = fly_perfect(nav, kT0, 1ms, 60s, [&](const Setpoint& sp) {
    EXPECT_DOUBLE_EQ(sp.position.x(), 3);
    EXPECT_DOUBLE_EQ(sp.position.y(), 4);
    EXPECT_DOUBLE_EQ(sp.yaw, 0.7);
    max_vz = std::max(max_vz, sp.velocity.z());
  });
  ASSERT_TRUE(nav.done());
  EXPECT_NEAR(max_vz, NavigatorConfig{}.climb_speed, 1e-9);
  EXPECT_NEAR(to_seconds(done - kT0), ramp_time(4.9, 1.0, 4.0), 1.5e-3);
  EXPECT_NEAR(nav.setpoint(done + 10s).position.z(), 5.0, 1e-12);
}

TEST(Navigator, LandFliesLevelThenDescendsAndDetectsTouchdown) {
  Navigator nav;
  const Vector3d from(10, 0, 5), pad(0, 0, 0);
  nav.land(kT0, from, pad);
  EXPECT_EQ(nav.phase(), Phase::kLand);
  const double level = ramp_time(10, 2, 4), descent = ramp_time(5, 0.5, 4);
  EXPECT_NEAR(nav.setpoint(kT0 + from_seconds(level / 2)).position.z(), 5, 1e-12);
  double max_down = 0;
  bool below_altitude_before_above_pad = false;
  const Time done = fly_perfect(nav, kT0, 1ms, 120s, [&](const Setpoint& sp) {
    max_down = std::max(max_down, -sp.velocity.z());
    if (sp.position.z() < 5 - 1e-9 && sp.position.x() > 1e-9)
      below_altitude_before_above_pad = true;
  });
  EXPECT_FALSE(below_altitude_before_above_pad);
  EXPECT_NEAR(max_down, NavigatorConfig{}.descent_speed, 1e-9);
  ASSERT_TRUE(nav.done());
  EXPECT_EQ(nav.phase(), Phase::kLanded);
  // Touchdown is detected once below touchdown_height (0.15 m) and slow: before the reference
  // reaches the pad, after it passed 0.15 m.
  const double t = to_seconds(done - kT0);
  EXPECT_LT(t, level + descent);
  EXPECT_GT(t, level + descent - ramp_time(0.15, 0.5, 4) - 0.01);
  EXPECT_LT((nav.setpoint(done + 5s).position - pad).norm(), 1e-12);

  // Hovering 0.5 m above the pad (ground effect, obstacle) is not landed; ground 10 cm higher
  // than expected is.
  Navigator hover;
  hover.land(kT0, Vector3d(0.1, 0, 3), pad);             // already above: descends directly
  const double diagonal = std::sqrt(0.1 * 0.1 + 3 * 3);  // s(1 s) = 0.5 (1 - 0.125) + 1/32
  EXPECT_NEAR(hover.setpoint(kT0 + 1s).position.x(), 0.1 - 0.1 * (0.4375 + 1.0 / 32) / diagonal,
              1e-9);
  for (Time t2 = kT0; t2 < kT0 + 20s; t2 += 10ms)
    hover.update(t2, Vector3d(0, 0, 0.5), Vector3d::Zero());
  EXPECT_FALSE(hover.done());
  hover.update(kT0 + 21s, Vector3d(0, 0, 0.1), Vector3d(0, 0, -0.1));
  EXPECT_TRUE(hover.done());
  EXPECT_EQ(hover.phase(), Phase::kLanded);
}

TEST(Navigator, YawFromWaypointsOrKept) {
  Navigator nav;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  nav.takeoff(kT0, Vector3d::Zero(), 2, 0.3);
  const Time up = fly_perfect(nav, kT0, 10ms, 30s);
  nav.fly_path(up, Vector3d(0, 0, 2),
               {{Vector3d(2, 0, 2), nan}, {Vector3d(2, 2, 2), 1.5}, {Vector3d(0, 2, 2), nan}});
  const double leg = ramp_time(2, 2, 4);
  EXPECT_DOUBLE_EQ(nav.setpoint(up + from_seconds(0.5 * leg)).yaw, 0.3);
  EXPECT_DOUBLE_EQ(nav.setpoint(up + from_seconds(1.5 * leg)).yaw, 1.5);
  EXPECT_DOUBLE_EQ(nav.setpoint(up + from_seconds(2.5 * leg)).yaw, 1.5);
  nav.go_to(up, Vector3d(0, 0, 2), Vector3d(1, 1, 2));
  EXPECT_DOUBLE_EQ(nav.setpoint(up + 10s).yaw, 0.3);
}

TEST(Navigator, HoldIsFixedAndNeverDone) {
  Navigator nav;
  EXPECT_EQ(nav.phase(), Phase::kIdle);
  nav.hold(kT0, Vector3d(1, 2, 3));
  for (Time t = kT0; t < kT0 + 100s; t += 100ms) {
    nav.update(t, Vector3d(1, 2, 3), Vector3d::Zero());
    EXPECT_FALSE(nav.done());
  }
  const Setpoint sp = nav.setpoint(kT0 + 1000s);
  EXPECT_EQ(sp.position, Vector3d(1, 2, 3));
  EXPECT_EQ(sp.velocity, Vector3d::Zero());
}

TEST(Navigator, EmptyPathIsDoneAtOnce) {
  Navigator nav;
  nav.fly_path(kT0, Vector3d(1, 1, 4), {});
  EXPECT_TRUE(nav.done());
  EXPECT_EQ(nav.waypoint_index(), 0u);
  EXPECT_EQ(nav.setpoint(kT0 + 1s).position, Vector3d(1, 1, 4));
  const auto path = lawnmower(4);
  nav.fly_path(kT0, Vector3d(1, 1, 4), path, path.size());
  EXPECT_TRUE(nav.done());
  EXPECT_EQ(nav.waypoint_index(), path.size());
}

TEST(Navigator, NonFiniteInputThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Navigator nav;
  const Vector3d bad(0, nan, 0), ok(0, 0, 1);
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message([&] { nav.takeoff(kT0, bad, 5, 0); }),
            "Navigator: takeoff start position is not finite");
  EXPECT_EQ(message([&] { nav.takeoff(kT0, ok, inf, 0); }),
            "Navigator: takeoff altitude is not finite");
  EXPECT_EQ(message([&] {
              nav.fly_path(kT0, ok, {{ok}, {bad}});
            }),
            "Navigator: path[1].position is not finite");
  EXPECT_EQ(message([&] { nav.fly_path(kT0, ok, {{ok, inf}}); }), "Navigator: path[0].yaw is inf");
  EXPECT_EQ(message([&] {
              nav.fly_path(kT0, ok, {{ok, 0, -1}});
            }),
            "Navigator: path[0].speed must be finite and >= 0");
  EXPECT_EQ(message([&] { nav.fly_path(kT0, ok, {{ok}}, 2); }),
            "Navigator: path start index 2 > path size 1");
  EXPECT_NE(message([&] { nav.go_to(kT0, ok, bad); }), "no throw");
  EXPECT_NE(message([&] { nav.hold(kT0, bad); }), "no throw");
  EXPECT_NE(message([&] { nav.land(kT0, bad, ok); }), "no throw");
  EXPECT_NE(message([&] { nav.resume(kT0, bad); }), "no throw");
  EXPECT_EQ(message([&] { nav.update(kT0, ok, Vector3d(inf, 0, 0)); }),
            "Navigator: estimated velocity is not finite");
  EXPECT_EQ(nav.phase(), Phase::kIdle);  // nothing was half-applied
  NavigatorConfig cfg;
  cfg.acceleration = 0;
  EXPECT_EQ(message([&] { Navigator n(cfg); }),
            "Navigator: config.acceleration must be finite and > 0, is 0.000000");
}

TEST(Navigator, Deterministic) {
  auto run = [] {
    Navigator nav;
    std::vector<Setpoint> out;
    nav.takeoff(kT0, Vector3d::Zero(), 5, 0);
    Time t = fly_perfect(nav, kT0, 10ms, 30s);
    nav.fly_path(t, nav.setpoint(t).position, lawnmower(5));
    // A wobbly tracker: lags behind and overshoots, deterministically.
    for (int i = 0; i < 20000 && !nav.done(); ++i, t += 10ms) {
      const Setpoint sp = nav.setpoint(t);
      const Vector3d p = sp.position - 0.4 * std::sin(i * 0.01) * sp.velocity;
      nav.update(t, p, sp.velocity * 0.9);
      out.push_back(sp);
    }
    nav.land(t, nav.setpoint(t).position, Vector3d::Zero());
    fly_perfect(nav, t, 10ms, 60s, [&](const Setpoint& sp) { out.push_back(sp); });
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].stamp, b[i].stamp);
    ASSERT_EQ(a[i].position, b[i].position);
    ASSERT_EQ(a[i].velocity, b[i].velocity);
    ASSERT_EQ(a[i].acceleration, b[i].acceleration);
  }
}

}  // namespace
}  // namespace aerie::navigation
