#include "coverage/lawnmower.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie::coverage {
namespace {

const Ring kField{{0, 0}, {90, 0}, {90, 60}, {0, 60}};  // counter-clockwise

TEST(Lawnmower, SpacingFollowsThePaper) {
  // d_max = (1 - 0.2) * 2 * 5 * tan(45 deg) = 8 m.
  EXPECT_NEAR(max_sweep_spacing(5, M_PI / 2, 0.2), 8.0, 1e-12);
  EXPECT_NEAR(max_sweep_spacing(10, M_PI / 2, 0), 20.0, 1e-12);
}

TEST(Lawnmower, TheFewestEquallySpacedSweepsThatCover) {
  const Sweeps s = sweeps_along(kField, Point(1, 0), 8, nullptr);
  EXPECT_EQ(s.count, 8);  // 60 m / 8 m rounded up
  EXPECT_NEAR(s.spacing, 7.5, 1e-12);
  ASSERT_EQ(s.lines.size(), 8u);
  EXPECT_NEAR(s.lines[0].first.y(), 3.75, 1e-12);  // the middle of the first strip
  EXPECT_NEAR(s.lines[0].first.x(), 0, 1e-12);
  EXPECT_NEAR(s.lines[0].second.x(), 90, 1e-12);
}

TEST(Lawnmower, SweepsExtendWhereASlantedEdgeLeavesTheirStripUnseen) {
  // A right trapezoid: the east edge slants, so each strip reaches beyond its sweep's chord.
  const Ring trapezoid{{0, 0}, {60, 0}, {40, 20}, {0, 20}};
  const Sweeps chord = sweeps_along(trapezoid, Point(1, 0), 10, nullptr, 10);
  const Sweeps seen = sweeps_along(trapezoid, Point(1, 0), 10, nullptr, 1);
  ASSERT_EQ(chord.lines.size(), 2u);
  EXPECT_NEAR(chord.lines[0].second.x(), 55, 1e-6);  // the chord ends at y = 5, x = 55
  EXPECT_NEAR(seen.lines[0].second.x(), 59, 1e-6);   // strip end 60 minus reach 1
  // In free space that stops at x = 57 the extension is cut back there.
  const FreeSpace space({{-10, -10}, {57, -10}, {57, 30}, {-10, 30}}, {});
  const Sweeps cut = sweeps_along(trapezoid, Point(1, 0), 10, &space, 1);
  EXPECT_NEAR(cut.lines[0].second.x(), 57, 1e-6);
}

TEST(Lawnmower, FourVariantsStartAtEitherEndOfEitherOuterSweep) {
  const Sweeps s = sweeps_along(kField, Point(1, 0), 8, nullptr);
  const auto v0 = lawnmower_path(s, 0), v1 = lawnmower_path(s, 1), v2 = lawnmower_path(s, 2),
             v3 = lawnmower_path(s, 3);
  ASSERT_EQ(v0.size(), 16u);
  EXPECT_EQ(v0.front(), s.lines.front().first);
  EXPECT_EQ(v1.front(), s.lines.back().first);
  EXPECT_EQ(v2.front(), s.lines.front().second);
  EXPECT_EQ(v3.front(), s.lines.back().second);
  // Boustrophedon: every sweep is flown, alternating direction.
  EXPECT_EQ(v0[1], s.lines[0].second);
  EXPECT_EQ(v0[2], s.lines[1].second);
  EXPECT_EQ(v0[3], s.lines[1].first);
}

TEST(Lawnmower, BestSweepsRunAlongTheLongSide) {
  const Sweeps s = best_sweeps(kField, 8, nullptr, Kinematics{});
  EXPECT_NEAR(std::abs(s.along.x()), 1, 1e-12);  // 8 sweeps of 90 m beat 12 of 60 m
  EXPECT_EQ(s.count, 8);
}

}  // namespace
}  // namespace aerie::coverage
