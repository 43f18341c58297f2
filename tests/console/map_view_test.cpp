// The map's enu <-> pixel transform: uniform scale, north up, centred, round trip.
#include "console/map_view.hpp"

#include <gtest/gtest.h>

namespace aerie::console {
namespace {

TEST(MapTransform, FitsTheExtentNorthUpWithOneScale) {
  // 100 m x 50 m into 400 x 400 px with 10 px margins: 3.8 px/m, limited by the width.
  const MapTransform t({-50, -25}, {50, 25}, {0, 0}, {400, 400}, 10);
  EXPECT_DOUBLE_EQ(t.pixels_per_metre(), 3.8);
  EXPECT_TRUE(t.to_pixel({0, 0}).isApprox(Eigen::Vector2d(200, 200)));
  EXPECT_TRUE(t.to_pixel({-50, 0}).isApprox(Eigen::Vector2d(10, 200)));
  // North is up: a point north of another has a smaller y.
  EXPECT_LT(t.to_pixel({0, 10}).y(), t.to_pixel({0, 0}).y());
  EXPECT_GT(t.to_pixel({10, 0}).x(), t.to_pixel({0, 0}).x());
  const Eigen::Vector2d p(12.5, -7.25);
  EXPECT_TRUE(t.to_enu(t.to_pixel(p)).isApprox(p));
}

TEST(MapTransform, AnEmptyExtentIsOneMetre) {
  const MapTransform t({5, 5}, {5, 5}, {100, 100}, {300, 200}, 0);
  EXPECT_DOUBLE_EQ(t.pixels_per_metre(), 100.0);
  EXPECT_TRUE(t.to_pixel({5, 5}).isApprox(Eigen::Vector2d(200, 150)));
}

}  // namespace
}  // namespace aerie::console
