#include "coverage/lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie::coverage {
namespace {

double area_of(const std::vector<Ring>& g) {
  double a = 0;
  for (const Ring& r : g) a += std::abs(signed_area(r));
  return a;
}

// A 90 m x 60 m field cut into two pieces at x = 0 (one grid must serve both).
std::vector<Ring> field() {
  return {{{-45, -30}, {0, -30}, {0, 30}, {-45, 30}}, {{0, -30}, {45, -30}, {45, 30}, {0, 30}}};
}

TEST(Lanes, OneGridOverAllPiecesWithTheFewestLanes) {
  const LaneGrid g = lane_grid(field(), Point(1, 0), 8);
  EXPECT_EQ(g.count, 8);  // 60 m / 8 m rounded up, not 8 per piece
  EXPECT_NEAR(g.spacing, 7.5, 1e-12);
  EXPECT_NEAR(g.lane(0), -26.25, 1e-12);
  // A lane through both pieces is one interval, shortened by the footprint's reach at the ends.
  const auto iv = lane_interval(field(), g, LaneSection{3}, 3.75);
  ASSERT_TRUE(iv.has_value());
  EXPECT_NEAR(iv->first, -41.25, 1e-9);
  EXPECT_NEAR(iv->second, 41.25, 1e-9);
}

TEST(Lanes, SharesAreWholePairsAndOneCutPairPartitioningTheArea) {
  const auto pieces = field();
  const LaneGrid g = lane_grid(pieces, Point(1, 0), 8);
  const auto whole = whole_lanes(pieces, g, 3.75);
  const auto shares = share_lanes(g, pieces, {1.0 / 3, 1.0 / 3, 1.0 / 3}, Point(-41, 0), whole);
  ASSERT_EQ(shares.size(), 3u);
  double total = 0;
  std::vector<Ring> all;
  for (const LaneShare& s : shares) {
    total += area_of(s.regions);
    all.insert(all.end(), s.regions.begin(), s.regions.end());
    // Every share flies an even number of lanes, so it ends at the side it started from.
    EXPECT_EQ(s.sections.size() % 2, 0u);
    for (const Ring& r : s.regions) EXPECT_TRUE(is_convex(r, 1e-9));
  }
  EXPECT_NEAR(total, 5400, 1e-6);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      EXPECT_TRUE(convex_interiors_disjoint(all[i], all[j], 1e-7)) << i << " " << j;
    }
  }
  // The outer groups own the parts of the cut pairs nearer the launch point (west).
  for (const LaneSection& s : shares[0].sections) {
    if (s.hi < 1e299) {
      EXPECT_LE(s.lo, -1e299);
    }
  }
  for (const LaneSection& s : shares[1].sections) EXPECT_GT(s.lo, -45);
}

TEST(Lanes, WaypointsLeaveOutObstaclesAndMoveBlockedEnds) {
  const FreeSpace space(
      {{-45, -30}, {45, -30}, {45, 30}, {-45, 30}},
      {{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}, {{-45, -5}, {-37, -5}, {-37, 5}, {-45, 5}}});
  const auto w = lane_waypoints(Point(-41.25, 3.75), Point(41.25, 3.75), space, 3.75);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_LT((w[0] - Point(-41.25, 5)).norm(), 1e-9);  // moved out of the landing zone
  EXPECT_LT((w[1] - Point(-37, 3.75)).norm(), 1e-9);
  EXPECT_LT((w[2] - Point(-5, 3.75)).norm(), 1e-9);
  EXPECT_LT((w[3] - Point(5, 3.75)).norm(), 1e-9);
  EXPECT_LT((w[4] - Point(41.25, 3.75)).norm(), 1e-9);
  // An end too far from free space is dropped.
  const auto v = lane_waypoints(Point(0, 0.5), Point(20, 0.5), space, 1);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_LT((v[0] - Point(5, 0.5)).norm(), 1e-9);
}

TEST(Lanes, PlacedLanesSeeTheThinStripBesideAnObstacleForTheirNeighbour) {
  // The MBZIRC arena: the edges at y = +-5 of the drop zone (in the middle) and the landing zone
  // (on the west edge) lie 1.25 m inside the strips of lanes 2 and 5.
  const std::vector<Ring> pieces{{{-45, -30}, {45, -30}, {45, -5}, {-45, -5}},
                                 {{-45, 5}, {45, 5}, {45, 30}, {-45, 30}},
                                 {{-37, -5}, {-5, -5}, {-5, 5}, {-37, 5}},
                                 {{5, -5}, {45, -5}, {45, 5}, {5, 5}}};
  LaneGrid g = lane_grid(pieces, Point(1, 0), 8);
  place_lanes(g, pieces, 10, 8);
  ASSERT_EQ(g.count, 8);
  EXPECT_NEAR(g.lane(2), -10, 1e-9);  // its footprint reaches the drop zone's edge
  EXPECT_NEAR(g.lane(5), 10, 1e-9);
  for (int k = 0; k + 1 < g.count; ++k) EXPECT_LE(g.lane(k + 1) - g.lane(k), 8 + 1e-9);
  // Lane 3's part east of x = -2 need not fly beside the drop zone: it starts east of it.
  const auto iv = lane_interval(pieces, g, LaneSection{3, -2, 1e300}, 3.75);
  ASSERT_TRUE(iv.has_value());
  EXPECT_NEAR(iv->first, 8.75, 1e-9);
  EXPECT_NEAR(iv->second, 41.25, 1e-9);
}

}  // namespace
}  // namespace aerie::coverage
