#include "coverage/coverage_check.hpp"

#include <gtest/gtest.h>

namespace aerie::coverage {
namespace {

TEST(CoverageCheck, OneSwathCoversItsRectangle) {
  FreeArea area;
  area.components.push_back(PolygonWithHoles{{{0, 0}, {10, 0}, {10, 4}, {0, 4}}, {}});
  area.area_m2 = 40;
  EXPECT_NEAR(coverage_ratio(area, {Swath{{0, 2}, {10, 2}, 4, 0}}), 1.0, 1e-12);
  EXPECT_NEAR(coverage_ratio(area, {Swath{{0, 1}, {10, 1}, 2, 0}}), 0.5, 1e-12);
}

}  // namespace
}  // namespace aerie::coverage
