#include "coverage/free_space.hpp"

#include <gtest/gtest.h>

#include "coverage/flight_time.hpp"

namespace aerie::coverage {
namespace {

// A 100 m x 60 m arena with a 20 m square obstacle in the middle (40..60, 20..40), and a
// keep-out (clockwise, as holes come) at the west edge.
FreeSpace arena() {
  return FreeSpace(
      {{0, 0}, {100, 0}, {100, 60}, {0, 60}},
      {{{40, 20}, {60, 20}, {60, 40}, {40, 40}}, {{-5, 25}, {-5, 35}, {5, 35}, {5, 25}}});
}

TEST(FreeSpace, PointsInsideObstaclesAreNotFreeButTheirEdgesAre) {
  const FreeSpace s = arena();
  EXPECT_TRUE(s.contains(Point(10, 10)));
  EXPECT_FALSE(s.contains(Point(50, 30)));
  EXPECT_TRUE(s.contains(Point(40, 30)));  // on the obstacle's edge
  EXPECT_FALSE(s.contains(Point(101, 30)));
  EXPECT_TRUE(s.contains(Point(100, 30)));  // on the boundary
  EXPECT_EQ(s.obstacle_at(Point(50, 30)), std::optional<std::size_t>(0));
  EXPECT_EQ(s.obstacle_at(Point(2, 30)), std::optional<std::size_t>(1));
  EXPECT_FALSE(s.obstacle_at(Point(40, 30)).has_value());
  EXPECT_TRUE(s.contains(Point(2, 30), FreeSpace::Ignore{1}));
}

TEST(FreeSpace, SegmentsMayRunAlongAnEdgeButNotThrough) {
  const FreeSpace s = arena();
  EXPECT_TRUE(s.segment_free(Point(10, 10), Point(90, 10)));
  EXPECT_FALSE(s.segment_free(Point(10, 30), Point(90, 30)));
  EXPECT_TRUE(s.segment_free(Point(30, 20), Point(70, 20)));   // along the obstacle's south edge
  EXPECT_TRUE(s.segment_free(Point(30, 10), Point(50, 20)));   // ending on its edge
  EXPECT_FALSE(s.segment_free(Point(40, 20), Point(60, 40)));  // its diagonal
  EXPECT_FALSE(s.segment_free(Point(10, 50), Point(10, 70)));  // leaves the arena
  EXPECT_TRUE(s.segment_free(Point(2, 20), Point(2, 40), FreeSpace::Ignore{1}));
  EXPECT_FALSE(s.segment_free(Point(2, 20), Point(2, 40)));
}

TEST(FreeSpace, FreeFractionStopsAtTheFirstObstacle) {
  const FreeSpace s = arena();
  EXPECT_NEAR(s.free_fraction(Point(20, 30), Point(60, 30)), 0.5, 1e-12);  // 20 of 40 m
  EXPECT_NEAR(s.free_fraction(Point(20, 10), Point(60, 10)), 1.0, 1e-12);
  EXPECT_EQ(s.free_fraction(Point(50, 30), Point(60, 10)), 0.0);  // starts inside
}

TEST(FreeSpace, ShortestPathGoesAroundAnObstacleByItsCorners) {
  const FreeSpace s = arena();
  const std::vector<Point> straight = s.shortest_path(Point(10, 10), Point(90, 10));
  EXPECT_EQ(straight, (std::vector<Point>{{10, 10}, {90, 10}}));
  const std::vector<Point> around = s.shortest_path(Point(30, 30), Point(70, 30));
  ASSERT_EQ(around.size(), 4u);  // over two corners of the same side
  EXPECT_EQ(around.front(), Point(30, 30));
  EXPECT_EQ(around.back(), Point(70, 30));
  EXPECT_NEAR(path_length(around), 2 * std::hypot(10, 10) + 20, 1e-9);
  for (std::size_t i = 1; i < around.size(); ++i)
    EXPECT_TRUE(s.segment_free(around[i - 1], around[i]));
}

TEST(FreeSpace, NoPathFromOrToABlockedPoint) {
  const FreeSpace s = arena();
  EXPECT_TRUE(s.shortest_path(Point(50, 30), Point(10, 10)).empty());
  EXPECT_TRUE(s.shortest_path(Point(10, 10), Point(200, 10)).empty());
  // Leaving the keep-out around a launch point is allowed when it is ignored.
  const auto out = s.shortest_path(Point(2, 30), Point(20, 30), FreeSpace::Ignore{1});
  EXPECT_EQ(out.size(), 2u);
}

}  // namespace
}  // namespace aerie::coverage
