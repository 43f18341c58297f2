#include "coverage/sharing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie::coverage {
namespace {

double area_of(const std::vector<Ring>& g) {
  double a = 0;
  for (const Ring& r : g) a += std::abs(signed_area(r));
  return a;
}

std::vector<Piece> two_rectangles() {
  return {make_piece({{0, 0}, {60, 0}, {60, 20}, {0, 20}}),
          make_piece({{0, 20}, {60, 20}, {60, 50}, {0, 50}})};
}

TEST(Sharing, BandsHoldTheirFractionsAndStayConvex) {
  const auto groups = share_in_bands(two_rectangles(), Point(1, 0), {0.5, 0.3, 0.2});
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_NEAR(area_of(groups[0]), 1500, 1e-6);
  EXPECT_NEAR(area_of(groups[1]), 900, 1e-6);
  EXPECT_NEAR(area_of(groups[2]), 600, 1e-6);
  for (const auto& g : groups) {
    for (const Ring& r : g) EXPECT_TRUE(is_convex(r, 1e-9));
  }
  // Bands run along x: the first band is the southern one.
  for (const Ring& r : groups[0]) EXPECT_LE(extent_along(r, Point(0, 1)).second, 25 + 1e-6);
}

TEST(Sharing, InOrderCutsOnlyThePieceWhereAShareEnds) {
  const auto pieces = two_rectangles();
  const auto groups = share_in_order(pieces, {0.25, 0.75}, {Point(0, 0), Point(0, 50)},
                                     [](const Ring&) { return Point(0, 1); });
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_NEAR(area_of(groups[0]), 750, 1e-6);
  EXPECT_NEAR(area_of(groups[1]), 2250, 1e-6);
  ASSERT_EQ(groups[0].size(), 1u);
  // Cut along y (the given direction): the first share is a 37.5 m x 20 m part of the first piece.
  const auto [x0, x1] = extent_along(groups[0][0], Point(1, 0));
  EXPECT_NEAR(x1 - x0, 37.5, 1e-6);
}

TEST(Sharing, VisitingOrderStartsNearTheStart) {
  std::vector<Piece> pieces;
  for (int i = 0; i < 6; ++i) {
    const double x = 10.0 * ((i * 7) % 6);
    pieces.push_back(make_piece({{x, 0}, {x + 10, 0}, {x + 10, 10}, {x, 10}}));
  }
  const auto order = visiting_order(pieces, Point(-5, 5));
  ASSERT_EQ(order.size(), 6u);
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_NEAR(pieces[order[k]].center.x(), 5 + 10.0 * static_cast<double>(k), 1e-9);
  }
}

}  // namespace
}  // namespace aerie::coverage
