// Target choice: region, holes, dropping zone, drop box, attempts, other agents' objects, class
// and confirmation, and the closest of the valid live ones.
#include "agent/pickup/target_choice.hpp"

#include <gtest/gtest.h>

namespace aerie::pickup {
namespace {

aerie_msgs::polygon_t rect(double x0, double y0, double x1, double y1, bool clockwise = false) {
  aerie_msgs::polygon_t p{};
  p.east = {x0, x1, x1, x0};
  p.north = {y0, y0, y1, y1};
  if (clockwise) {
    std::swap(p.east[1], p.east[3]);
    std::swap(p.north[1], p.north[3]);
  }
  p.num_points = 4;
  return p;
}

tracking::Track disc(int id, double x, double y, bool confirmed = true) {
  tracking::Track t;
  t.id = id;
  t.colour = 1;
  t.x.head<3>() = Eigen::Vector3d(x, y, 0);
  t.confirm_needed = 3;
  t.hits = confirmed ? 3 : 2;
  return t;
}

TargetArea area() {
  TargetArea a;
  aerie_msgs::region_t r{};
  r.outer = rect(0, 0, 40, 20);
  r.holes = {rect(30, 10, 35, 15, true)};
  r.num_holes = 1;
  a.regions = {r};
  a.dropping_zone = rect(0, 0, 5, 5);
  a.dropbox = {20, 10};
  return a;
}

TEST(TargetChoice, PolygonContainment) {
  const aerie_msgs::polygon_t p = rect(0, 0, 2, 1);
  EXPECT_TRUE(contains(p, {1, 0.5}));
  EXPECT_FALSE(contains(p, {2.5, 0.5}));
  EXPECT_FALSE(contains(p, {1, -0.1}));
  EXPECT_FALSE(contains(aerie_msgs::polygon_t{}, {0, 0}));  // empty: contains nothing
  const TargetArea a = area();
  EXPECT_TRUE(contains(a.regions[0], {10, 10}));
  EXPECT_FALSE(contains(a.regions[0], {32, 12}));  // in the hole
}

TEST(TargetChoice, JudgesEveryRule) {
  const TargetArea a = area();
  const TargetRules rules;
  const std::map<int, int> none;
  EXPECT_EQ(judge(disc(1, 10, 10), a, none, {}, rules), TargetVerdict::kValid);
  EXPECT_EQ(judge(disc(1, 10, 10, false), a, none, {}, rules), TargetVerdict::kUnconfirmed);
  tracking::Track large = disc(1, 10, 10);
  large.large = true;
  EXPECT_EQ(judge(large, a, none, {}, rules), TargetVerdict::kLarge);
  EXPECT_EQ(judge(disc(1, 50, 10), a, none, {}, rules), TargetVerdict::kOutsideRegion);
  EXPECT_EQ(judge(disc(1, 32, 12), a, none, {}, rules), TargetVerdict::kOutsideRegion);
  EXPECT_EQ(judge(disc(1, 2, 2), a, none, {}, rules), TargetVerdict::kInDroppingZone);
  EXPECT_EQ(judge(disc(1, 21, 10.5), a, none, {}, rules), TargetVerdict::kNearDropbox);
  EXPECT_EQ(judge(disc(1, 23, 10), a, none, {}, rules), TargetVerdict::kValid);
  EXPECT_EQ(judge(disc(7, 10, 10), a, {{7, 3}}, {}, rules), TargetVerdict::kTooManyAttempts);
  EXPECT_EQ(judge(disc(7, 10, 10), a, {{7, 2}}, {}, rules), TargetVerdict::kValid);
  EXPECT_EQ(judge(disc(1, 10, 10), a, none, {{10.3, 10.2}}, rules), TargetVerdict::kTakenByOther);
  EXPECT_EQ(judge(disc(1, 10, 10), a, none, {{11, 10}}, rules), TargetVerdict::kValid);
  TargetArea nowhere = a;
  nowhere.regions.clear();
  EXPECT_EQ(judge(disc(1, 10, 10), nowhere, none, {}, rules), TargetVerdict::kOutsideRegion);
}

TEST(TargetChoice, ClosestValidTrack) {
  const TargetArea a = area();
  const TargetRules rules;
  const std::vector<tracking::Track> tracks = {disc(1, 15, 10), disc(2, 11, 10, false),
                                               disc(3, 8, 14), disc(4, 2, 2), disc(5, 25, 10)};
  const Eigen::Vector3d mav(10, 10, 5);
  TargetRules rules_far = rules;
  rules_far.max_distance_m = 100;
  EXPECT_EQ(choose_target(tracks, mav, 0, a, {}, {}, rules_far),
            3);  // 2 unconfirmed, 4 in the zone
  EXPECT_EQ(choose_target(tracks, mav, 0, a, {{3, 3}}, {}, rules_far), 1);
  EXPECT_EQ(choose_target(tracks, mav, 0, a, {{3, 3}}, {{15, 10}}, rules_far), 5);
  EXPECT_EQ(choose_target(tracks, mav, 0, a, {{3, 3}, {5, 9}}, {{15, 10}}, rules_far),
            std::nullopt);
  EXPECT_EQ(choose_target({}, mav, 0, a, {}, {}, rules), std::nullopt);
  // Too far from the MAV (beyond max_distance_m): not yet.
  EXPECT_EQ(choose_target({disc(6, 15, 10)}, Eigen::Vector3d(10, 10, 5), 0, a, {}, {}, rules),
            std::nullopt);
  EXPECT_EQ(choose_target({disc(6, 13, 10)}, Eigen::Vector3d(10, 10, 5), 0, a, {}, {}, rules), 6);
  // A moving disc only once its velocity had time to settle.
  tracking::Track moving = disc(8, 11, 10);
  moving.moving = true;
  EXPECT_EQ(choose_target({moving}, mav, 0, a, {}, {}, rules), std::nullopt);
  moving.hits = rules.moving_min_hits;
  EXPECT_EQ(choose_target({moving}, mav, 0, a, {}, {}, rules), 8);
}

TEST(TargetChoice, OnlyALiveTrackIsChosen) {
  const TargetArea a = area();
  const TargetRules rules;  // reacquire_after 0.4 s
  const Eigen::Vector3d mav(10, 10, 5);
  // A static disc seen from afar that nobody has detected since, closer than the one in view.
  tracking::Track out_of_sight = disc(1, 11, 10);
  out_of_sight.seen_s = 100.0;
  tracking::Track in_view = disc(2, 12, 10);
  in_view.seen_s = 102.1;
  EXPECT_EQ(choose_target({out_of_sight, in_view}, mav, 102.2, a, {}, {}, rules), 2);
  EXPECT_EQ(choose_target({out_of_sight}, mav, 102.2, a, {}, {}, rules), std::nullopt);
  EXPECT_EQ(choose_target({out_of_sight}, mav, 100.3, a, {}, {}, rules), 1);
}

TEST(TargetChoice, ReacquiresAMovingTargetUnderANewId) {
  const TargetRules rules;
  tracking::Track target = disc(4, 10, 10);
  target.colour = 4;
  target.x(3) = 1.0;  // 1 m/s east
  target.stamp_s = target.seen_s = 100.0;
  tracking::Track successor = disc(9, 11.1, 10.1, false);
  successor.colour = 4;
  successor.seen_s = 101.0;
  tracking::Track other_colour = disc(10, 11.0, 10.0);
  other_colour.seen_s = 101.0;
  tracking::Track far = disc(11, 14, 10);
  far.colour = 4;
  far.seen_s = 101.0;
  // Still detected: keep it.
  tracking::Track live = target;
  live.seen_s = 100.9;
  EXPECT_EQ(reacquire({live, successor}, target, 101.0, rules), std::nullopt);
  // Ended (or unseen for longer than reacquire_after): the successor near its prediction.
  EXPECT_EQ(reacquire({successor, other_colour, far}, target, 101.0, rules), 9);
  EXPECT_EQ(reacquire({target, successor}, target, 101.0, rules), 9);
  EXPECT_EQ(reacquire({other_colour, far}, target, 101.0, rules), std::nullopt);
  // Turned back at the arena's edge: near where it was, not where it was predicted.
  tracking::Track turned = disc(12, 9.7, 10.2, false);
  turned.colour = 4;
  turned.seen_s = 101.0;
  EXPECT_EQ(reacquire({turned}, target, 101.0, rules), 12);
}

}  // namespace
}  // namespace aerie::pickup
