// The interception planner: the graph's answer in each mode, and closed-loop "flights" of a
// kinematic MAV that follows the plan replanned at 50 Hz (it moves exactly along the plan for
// 20 ms, then plans again) against the platform driving the figure eight.
#include "agent/landing/interception_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "agent/landing/track.hpp"

namespace aerie::landing {
namespace {

constexpr double kDeck = 1.5;
constexpr double kSpeed = 15 / 3.6;

// The platform's true future on the track: s0 + v t, on the centre line, every 0.1 s for 8 s.
std::vector<PredictedPoint> drive(const Track& track, double s0, double dir = 1) {
  std::vector<PredictedPoint> out;
  for (int k = 1; k <= 80; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d p = track.position(s0 + dir * kSpeed * t, 0);
    out.push_back({t, {p.x(), p.y(), kDeck}});
  }
  return out;
}

PlanRequest request(PlannerMode mode, const Track& track, double s0,
                    const std::vector<PredictedPoint>& future, const KinematicState& mav) {
  PlanRequest r;
  r.mode = mode;
  r.mav = mav;
  r.deck_z_m = kDeck;
  r.platform_position = track.position(s0, 0);
  r.platform_velocity = track.tangent(s0) * kSpeed;
  r.platform = future;
  return r;
}

void expect_all_feasible(const Plan& p, const PlannerConfig& c) {
  ASSERT_FALSE(p.segments.empty());
  StateLimits s;
  s.speed_max_mps = c.speed_max_mps;
  s.altitude_min_m = 0;
  EXPECT_EQ(p.segments.front().input_feasibility(c.input), Feasibility::kFeasible);
  EXPECT_EQ(p.segments.front().speed_feasibility(s), Feasibility::kFeasible);
}

TEST(InterceptionPlanner, SearchHoversOverTheSearchPoint) {
  const InterceptionPlanner planner;
  PlanRequest r;
  r.mode = PlannerMode::kSearch;
  r.search_xy = {5, -3};
  r.mav.position = {0, -28, 2};
  const Plan p = planner.plan(r);
  ASSERT_TRUE(p.feasible);
  expect_all_feasible(p, planner.config());
  const KinematicState end = p.at(p.intercept_s);
  EXPECT_LT((end.position - Eigen::Vector3d(5, -3, planner.config().search_altitude_m)).norm(),
            1e-6);
  EXPECT_LT(end.velocity.norm(), 1e-6);
  EXPECT_LT(p.intercept_s, 12);  // 26 m at the input limits
  EXPECT_GT(p.intercept_s, 4);
  // Held there afterwards.
  EXPECT_LT((p.at(p.duration() + 3).position - end.position).norm(), 1e-6);
}

TEST(InterceptionPlanner, FollowInterceptsTwoMetresAboveTheDeckAtItsVelocity) {
  const Track track = Track::figure_eight({});
  const InterceptionPlanner planner;
  KinematicState mav;
  const double s0 = 10;  // on the straight
  const Eigen::Vector2d start = track.position(s0, 0);
  mav.position = {start.x() - 6, start.y() + 4, 6};
  const auto future = drive(track, s0);
  const Plan p = planner.plan(request(PlannerMode::kFollow, track, s0, future, mav));
  ASSERT_TRUE(p.feasible);
  expect_all_feasible(p, planner.config());
  const KinematicState at = p.at(p.intercept_s);
  const Eigen::Vector2d deck = track.position(s0 + kSpeed * p.intercept_s, 0);
  EXPECT_LT((at.position.head<2>() - deck).norm(), 0.05);
  EXPECT_NEAR(at.position.z(), kDeck + 2, 1e-6);
  EXPECT_LT((at.velocity.head<2>() - track.tangent(s0 + kSpeed * p.intercept_s) * kSpeed).norm(),
            0.1);
  // Later than now, sooner than the horizon; the graph evaluated every interception.
  EXPECT_GT(p.intercept_s, 1);
  EXPECT_LT(p.intercept_s, 7.8);
  EXPECT_GE(p.edges_evaluated, 40);
}

// A kinematic MAV that moves along the plan for one 50 Hz period, then replans; a final
// approach ends at contact (the MAV at the deck's height).
struct Flight {
  double max_offset_late = 0;    // [m] from the target, in the last 3 s
  double max_descent = 0;        // [m/s]
  double contact_s = -1;         // [s] when the MAV reached the deck (final approach)
  double final_rel_speed = 1e9;  // [m/s] horizontal
  int infeasible_plans = 0;
};

Flight fly(PlannerMode mode, double seconds, KinematicState mav, double s0) {
  const Track track = Track::figure_eight({});
  const InterceptionPlanner planner;
  Flight f;
  const double dt = 0.02;
  std::vector<double> offsets;
  for (int k = 0; k * dt < seconds; ++k) {
    const double s = s0 + kSpeed * k * dt;
    const auto future = drive(track, s);
    const Plan p = planner.plan(request(mode, track, s, future, mav));
    if (!p.feasible) ++f.infeasible_plans;
    mav = p.at(dt);
    f.max_descent = std::max(f.max_descent, -mav.velocity.z());
    const Eigen::Vector2d deck = track.position(s + kSpeed * dt, 0);
    const Eigen::Vector2d rel_v = mav.velocity.head<2>() - track.tangent(s + kSpeed * dt) * kSpeed;
    double off = (mav.position.head<2>() - deck).norm();
    if (mode == PlannerMode::kFollow) off = std::hypot(off, mav.position.z() - kDeck - 2);
    offsets.push_back(off);
    f.final_rel_speed = rel_v.norm();
    if (mode == PlannerMode::kFinalApproach && mav.position.z() <= kDeck) {
      f.contact_s = (k + 1) * dt;
      break;
    }
  }
  const std::size_t late = std::min<std::size_t>(offsets.size(), 150);
  for (std::size_t i = offsets.size() - late; i < offsets.size(); ++i)
    f.max_offset_late = std::max(f.max_offset_late, offsets[i]);
  return f;
}

TEST(InterceptionPlanner, ReplannedAt50HzItRidesAboveTheDeckRoundTheEight) {
  // From a hover 10 m up beside the track, following the deck through a straight and a circle.
  KinematicState mav;
  mav.position = {-8, 6, 10};
  const Flight f = fly(PlannerMode::kFollow, 20, mav, 0);
  EXPECT_EQ(f.infeasible_plans, 0);
  EXPECT_LT(f.max_offset_late, 0.05);
  EXPECT_LT(f.final_rel_speed, 0.05);
}

TEST(InterceptionPlanner, FinalApproachDescendsOntoTheDeckBelowTheDescentLimit) {
  const Track track = Track::figure_eight({});
  const double s0 = 80;  // on the east circle
  KinematicState mav;
  const Eigen::Vector2d p = track.position(s0, 0);
  mav.position = {p.x(), p.y(), kDeck + 2};
  mav.velocity.head<2>() = track.tangent(s0) * kSpeed;
  const Flight f = fly(PlannerMode::kFinalApproach, 10, mav, s0);
  EXPECT_EQ(f.infeasible_plans, 0);
  EXPECT_LE(f.max_descent, 0.75);
  EXPECT_GT(f.contact_s, 2 / 0.75);  // 2 m, never faster than 0.75 m/s
  EXPECT_LT(f.contact_s, 6);
  EXPECT_LT(f.max_offset_late, 0.05);
  EXPECT_LT(f.final_rel_speed, 0.05);
}

TEST(InterceptionPlanner, OutOfReachFliesTheGentlestInterception) {
  const Track track = Track::figure_eight({});
  const InterceptionPlanner planner;
  KinematicState mav;
  mav.position = {300, 300, 10};
  const auto future = drive(track, 0);
  const Plan p = planner.plan(request(PlannerMode::kFollow, track, 0, future, mav));
  EXPECT_FALSE(p.feasible);
  ASSERT_FALSE(p.segments.empty());
  EXPECT_NEAR(p.intercept_s, 7.8, 1e-9);  // the last target before the prediction's end
}

TEST(InterceptionPlanner, RefusesBadConfigurationsAndRequests) {
  PlannerConfig c;
  c.descent_speed_mps = 0.9;  // above the 0.75 m/s limit
  EXPECT_THROW(InterceptionPlanner{c}, std::invalid_argument);
  c = {};
  c.node_step_s = 0;
  EXPECT_THROW(InterceptionPlanner{c}, std::invalid_argument);
  const InterceptionPlanner planner;
  PlanRequest r;
  r.mode = PlannerMode::kFollow;  // without a prediction
  EXPECT_THROW(planner.plan(r), std::invalid_argument);
  const std::vector<PredictedPoint> far = {{9, {0, 0, kDeck}}, {10, {1, 0, kDeck}}};
  r.platform = far;  // nothing within the 8 s horizon
  EXPECT_THROW(planner.plan(r), std::invalid_argument);
  r.mode = PlannerMode::kSearch;
  r.mav.position.x() = std::nan("");
  EXPECT_THROW(planner.plan(r), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::landing
