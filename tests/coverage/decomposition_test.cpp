#include "coverage/decomposition.hpp"

#include <gtest/gtest.h>

#include "coverage/arena.hpp"
#include "coverage/free_area.hpp"

namespace aerie::coverage {
namespace {

const std::string kData = std::string(AERIE_SOURCE_DIR) + "/tests/data/polygons/";

double count_cost(const std::vector<Ring>& pieces) { return static_cast<double>(pieces.size()); }

TEST(Decomposition, EveryShippedArenaGivesAValidDecomposition) {
  for (const char* f :
       {"mbzirc_ch3", "l_field", "rect_two_holes", "cup_octagon", "collinear_2575"}) {
    const FreeArea free = compute_free_area(snapped(load_arena_geojson(kData + f + ".geojson")));
    for (const PolygonWithHoles& c : free.components) {
      const Decomposition d = convex_decomposition(c, count_cost);
      EXPECT_EQ(validate_decomposition(c, d.pieces), "") << f;
      EXPECT_FALSE(d.method.empty());
    }
  }
}

TEST(Decomposition, TheTaskArenaSplitsIntoFourRectangles) {
  const FreeArea free =
      compute_free_area(snapped(load_arena_geojson(kData + "mbzirc_ch3.geojson")));
  ASSERT_EQ(free.components.size(), 1u);
  ASSERT_EQ(free.components[0].holes.size(), 1u);  // the dropping zone
  const Decomposition d = convex_decomposition(free.components[0], count_cost);
  EXPECT_EQ(d.pieces.size(), 4u) << d.method;  // fewest pieces: four rectangles around DZ and LZ
}

TEST(Decomposition, ValidationCatchesBadDecompositions) {
  const PolygonWithHoles square{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {}};
  EXPECT_EQ(validate_decomposition(square, {square.outer}), "");
  const Ring left{{0, 0}, {6, 0}, {6, 10}, {0, 10}};
  const Ring right{{5, 0}, {10, 0}, {10, 10}, {5, 10}};
  EXPECT_NE(validate_decomposition(square, {left, right}).find("sum"), std::string::npos);
  const Ring l_shape{{0, 0}, {10, 0}, {10, 5}, {5, 5}, {5, 10}, {0, 10}};
  EXPECT_NE(validate_decomposition(square, {l_shape}).find("not convex"), std::string::npos);
  const Ring half{{0, 0}, {10, 0}, {10, 5}, {0, 5}};
  EXPECT_NE(validate_decomposition(square, {half}).find("sum"), std::string::npos);
}

TEST(Decomposition, MergeKeepsAreaAndConvexity) {
  const Ring a{{0, 0}, {5, 0}, {5, 10}, {0, 10}};
  const Ring b{{5, 0}, {10, 0}, {10, 10}, {5, 10}};
  const Ring c{{10, 0}, {12, 0}, {10, 3}};
  const auto merged =
      merge_convex({a, b, c}, [](const Ring&, const Ring&, const Ring&) { return true; });
  ASSERT_EQ(merged.size(), 2u);
  double sum = 0;
  for (const Ring& r : merged) {
    EXPECT_TRUE(is_convex(r, kConvexTolerance));
    sum += std::abs(signed_area(r));
  }
  EXPECT_DOUBLE_EQ(sum, 103);
}

}  // namespace
}  // namespace aerie::coverage
