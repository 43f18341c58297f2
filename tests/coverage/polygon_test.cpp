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

}  // namespace
}  // namespace aerie::coverage
