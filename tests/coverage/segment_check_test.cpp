#include "coverage/segment_check.hpp"

#include <gtest/gtest.h>

namespace aerie::coverage {
namespace {

const Ring kSquare{{40, 20}, {60, 20}, {60, 40}, {40, 40}};
const Ring kArena{{0, 0}, {100, 0}, {100, 60}, {0, 60}};
constexpr double kTol = 1e-6;

TEST(SegmentCheck, ASegmentThroughAnObstacleEntersIt) {
  EXPECT_TRUE(segment_enters(Point(30, 30), Point(70, 30), kSquare, kTol));
  EXPECT_TRUE(segment_enters(Point(40, 20), Point(60, 40), kSquare, kTol));  // corner to corner
  EXPECT_TRUE(segment_enters(Point(50, 30), Point(50, 31), kSquare, kTol));  // wholly inside
  EXPECT_TRUE(segment_enters(Point(45, 10), Point(45, 21), kSquare, kTol));  // ends 1 m inside
}

TEST(SegmentCheck, TouchingOrRunningAlongAnObstacleDoesNotEnterIt) {
  EXPECT_FALSE(segment_enters(Point(30, 20), Point(70, 20), kSquare, kTol));  // along an edge
  EXPECT_FALSE(segment_enters(Point(30, 10), Point(50, 20), kSquare, kTol));  // ends on an edge
  EXPECT_FALSE(segment_enters(Point(30, 30), Point(40, 20), kSquare, kTol));  // to a corner
  EXPECT_FALSE(segment_enters(Point(30, 10), Point(39, 50), kSquare, kTol));  // passes by
}

TEST(SegmentCheck, ToleranceForgivesFloatingPointOnAnEdge) {
  // 1e-9 m inside the south edge along its whole length: a waypoint computed in floating point.
  EXPECT_FALSE(segment_enters(Point(42, 20 + 1e-9), Point(58, 20 + 1e-9), kSquare, kTol));
  EXPECT_TRUE(segment_enters(Point(42, 20 + 1e-9), Point(58, 20 + 1e-9), kSquare, 0));
  EXPECT_TRUE(segment_enters(Point(42, 20 + 1e-3), Point(58, 20 + 1e-3), kSquare, kTol));
}

TEST(SegmentCheck, LeavingTheArenaIsFound) {
  EXPECT_FALSE(segment_leaves(Point(10, 10), Point(90, 50), kArena, kTol));
  EXPECT_FALSE(segment_leaves(Point(0, 0), Point(100, 0), kArena, kTol));  // along the boundary
  EXPECT_TRUE(segment_leaves(Point(10, 10), Point(110, 10), kArena, kTol));
  // Across a notch: the arena is not convex.
  const Ring notched{{0, 0}, {100, 0}, {100, 60}, {50, 30}, {0, 60}};
  EXPECT_TRUE(segment_leaves(Point(10, 55), Point(90, 55), notched, kTol));
  EXPECT_FALSE(segment_leaves(Point(10, 20), Point(90, 20), notched, kTol));
}

TEST(SegmentCheck, StrictlyInsideIsExact) {
  EXPECT_TRUE(strictly_inside(Point(50, 30), kSquare));
  EXPECT_FALSE(strictly_inside(Point(40, 30), kSquare));
  EXPECT_FALSE(strictly_inside(Point(40 - 1e-12, 30), kSquare));
  EXPECT_TRUE(strictly_inside(Point(40 + 1e-12, 30), kSquare));
}

}  // namespace
}  // namespace aerie::coverage
