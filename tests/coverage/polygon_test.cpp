#include "coverage/polygon.hpp"

#include <gtest/gtest.h>

namespace aerie::coverage {
namespace {

TEST(Polygon, SignedAreaFollowsOrientation) {
  Ring square{{0, 0}, {2, 0}, {2, 3}, {0, 3}};
  EXPECT_DOUBLE_EQ(signed_area(square), 6);
  orient(square, false);
  EXPECT_DOUBLE_EQ(signed_area(square), -6);
  orient(square, false);
  EXPECT_DOUBLE_EQ(signed_area(square), -6);
}

TEST(Polygon, AreaSubtractsHoles) {
  PolygonWithHoles p{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{1, 1}, {1, 2}, {2, 2}, {2, 1}}}};
  EXPECT_DOUBLE_EQ(area(p), 99);
}

TEST(Polygon, CentroidOfARectangleIsItsMiddle) {
  const Ring r{{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  EXPECT_NEAR(centroid(r).x(), 2, 1e-12);
  EXPECT_NEAR(centroid(r).y(), 1, 1e-12);
}

TEST(Polygon, ConvexityNeedsCounterClockwiseLeftTurns) {
  Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(is_convex(square));
  const Ring dent{{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}};
  EXPECT_FALSE(is_convex(dent));
  EXPECT_TRUE(is_convex(Ring{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}));  // straight on
  const Ring nearly{{0, 0}, {1, 1e-6}, {2, 0}, {2, 2}, {0, 2}};          // 1 um reflex
  EXPECT_FALSE(is_convex(nearly));
  EXPECT_TRUE(is_convex(nearly, 1e-4));
  orient(square, false);
  EXPECT_FALSE(is_convex(square));
}

TEST(Polygon, SimpleRingsDoNotCrossThemselves) {
  EXPECT_TRUE(is_simple(Ring{{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_FALSE(is_simple(Ring{{0, 0}, {2, 2}, {2, 0}, {0, 2}}));  // a bow tie
}

TEST(Polygon, HullDropsInnerAndCollinearPoints) {
  const Ring hull = convex_hull({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_GT(signed_area(hull), 0);
  EXPECT_DOUBLE_EQ(signed_area(hull), 4);
}

TEST(Polygon, RemoveCollinearKeepsTheCorners) {
  const Ring r = remove_collinear({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(r), 4);
}

TEST(Polygon, ClipLeftKeepsTheHalfPlaneLeftOfTheLine) {
  const Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Ring lower = clip_left(square, Point(0, 1), Point(-1, 0));  // left of westward y = 1
  EXPECT_NEAR(signed_area(lower), 2, 1e-12);
  for (const Point& p : lower) EXPECT_LE(p.y(), 1 + 1e-12);
  EXPECT_TRUE(clip_left(square, Point(0, 3), Point(1, 0)).empty());  // nothing above y = 3
  EXPECT_NEAR(signed_area(clip_left(square, Point(0, -1), Point(1, 0))), 4, 1e-12);
}

TEST(Polygon, InRingCountsTheBoundaryWithinTolerance) {
  const Ring l{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};  // an L
  EXPECT_TRUE(in_ring(l, Point(0.5, 3)));
  EXPECT_FALSE(in_ring(l, Point(3, 3)));
  EXPECT_TRUE(in_ring(l, Point(4, 0.5)));  // on the edge
  EXPECT_FALSE(in_ring(l, Point(4.1, 0.5), 0.05));
  EXPECT_TRUE(in_ring(l, Point(4.1, 0.5), 0.2));
}

TEST(Polygon, DistanceToASegmentIsToItsNearestPoint) {
  EXPECT_DOUBLE_EQ(distance_to_segment(Point(1, 1), Point(0, 0), Point(2, 0)), 1);
  EXPECT_DOUBLE_EQ(distance_to_segment(Point(5, 0), Point(0, 0), Point(2, 0)), 3);
  EXPECT_DOUBLE_EQ(distance_to_segment(Point(3, 4), Point(0, 0), Point(0, 0)), 5);
}

TEST(Polygon, ConvexRingsSharingAnEdgeAreDisjoint) {
  const Ring a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Ring b{{2, 0}, {4, 0}, {4, 2}, {2, 2}};
  const Ring c{{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  EXPECT_TRUE(convex_interiors_disjoint(a, b));
  EXPECT_FALSE(convex_interiors_disjoint(a, c));
}

TEST(Polygon, BoxesAndExtents) {
  const Ring r{{1, 2}, {5, 2}, {5, 3}, {1, 3}};
  const Box b = box_of(r);
  EXPECT_EQ(b.x0, 1);
  EXPECT_EQ(b.y1, 3);
  EXPECT_TRUE(b.near(Point(0.5, 2.5), 0.5));
  EXPECT_FALSE(b.near(Point(0.4, 2.5), 0.5));
  EXPECT_TRUE(b.meets(Point(0, 0), Point(2, 5), 0));
  EXPECT_FALSE(b.meets(Point(6, 0), Point(7, 5), 0));
  const auto [lo, hi] = extent_along(r, Point(1, 0));
  EXPECT_EQ(lo, 1);
  EXPECT_EQ(hi, 5);
}

}  // namespace
}  // namespace aerie::coverage
