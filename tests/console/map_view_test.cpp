// The map's enu <-> pixel transform: uniform scale, north up, centred, round trip; the
// triangulation that fills the plan preview's regions.
#include "console/map_view.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

double area(const Ring& r) {
  double a2 = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& p = r[i];
    const auto& q = r[(i + 1) % r.size()];
    a2 += p.x() * q.y() - q.x() * p.y();
  }
  return std::abs(a2) / 2;
}

// The triangles cover the polygon: n - 2 of them, their areas summing to its area, each inside
// it (its centroid is), whichever way round the ring goes.
void expect_covers(const Ring& ring) {
  const auto tris = triangulate(ring);
  ASSERT_EQ(tris.size(), ring.size() - 2);
  double sum = 0;
  for (const auto& t : tris) {
    const Ring tri{ring[t[0]], ring[t[1]], ring[t[2]]};
    sum += area(tri);
    const Eigen::Vector2d c = (tri[0] + tri[1] + tri[2]) / 3;
    bool inside = false;  // even-odd rule
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
      if ((ring[i].y() > c.y()) != (ring[j].y() > c.y()) &&
          c.x() <
              (ring[j].x() - ring[i].x()) * (c.y() - ring[i].y()) / (ring[j].y() - ring[i].y()) +
                  ring[i].x())
        inside = !inside;
    EXPECT_TRUE(inside) << c.transpose();
  }
  EXPECT_NEAR(sum, area(ring), 1e-9);
}

TEST(Triangulate, CoversConvexAndConcaveRingsEitherWayRound) {
  Ring square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  expect_covers(square);
  // An L: the corner at (4, 4) is reflex.
  Ring l{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  expect_covers(l);
  std::reverse(l.begin(), l.end());
  expect_covers(l);
  // A comb with three teeth.
  Ring comb{{0, 0}, {9, 0}, {9, 6}, {8, 6}, {8, 2}, {6, 2}, {6, 6}, {5, 6},
            {5, 2}, {3, 2}, {3, 6}, {2, 6}, {2, 2}, {1, 2}, {1, 6}, {0, 6}};
  expect_covers(comb);
}

TEST(Triangulate, NothingForFewerThanThreePoints) {
  EXPECT_TRUE(triangulate({}).empty());
  EXPECT_TRUE(triangulate({{0, 0}, {1, 1}}).empty());
}

}  // namespace
}  // namespace aerie::console
