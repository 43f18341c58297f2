#include "coverage/visit_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace aerie::coverage {
namespace {

double transit(const std::vector<Part>& flown, const Point& start, const Point& end) {
  double d = 0;
  Point at = start;
  for (const auto& [in, out] : flown) {
    d += (in - at).norm();
    at = out;
  }
  return d + (end - at).norm();
}

// Every order and direction, for comparison.
double brute_force(const std::vector<Part>& parts, const Point& start, const Point& end) {
  std::vector<std::size_t> perm(parts.size());
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    for (std::size_t dirs = 0; dirs < (std::size_t{1} << parts.size()); ++dirs) {
      std::vector<Part> flown;
      for (std::size_t k = 0; k < perm.size(); ++k) {
        const Part& p = parts[perm[k]];
        flown.push_back(dirs >> k & 1 ? Part{p.second, p.first} : p);
      }
      best = std::min(best, transit(flown, start, end));
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(VisitOrder, FindsTheShortestTransitsOfEveryOrderAndDirection) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> xy(-50, 50);
  for (std::size_t m = 1; m <= 6; ++m) {
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<Part> parts;
      for (std::size_t i = 0; i < m; ++i)
        parts.emplace_back(Point(xy(rng), xy(rng)), Point(xy(rng), xy(rng)));
      const Point start(xy(rng), xy(rng)), end(xy(rng), xy(rng));
      const std::vector<Part> flown = visit_order(parts, start, end);
      ASSERT_EQ(flown.size(), m);
      for (const Part& p : parts) {  // each part once, in one of its directions
        EXPECT_EQ(std::count_if(flown.begin(), flown.end(),
                                [&](const Part& f) {
                                  return f == p || f == Part{p.second, p.first};
                                }),
                  1);
      }
      EXPECT_NEAR(transit(flown, start, end), brute_force(parts, start, end), 1e-9);
    }
  }
}

TEST(VisitOrder, LanesAreFlownOutAndBack) {
  // Three parallel lanes 8 m apart, start and end at the west.
  const std::vector<Part> lanes{{{0, 0}, {40, 0}}, {{0, 8}, {40, 8}}, {{0, 16}, {40, 16}}};
  const auto flown = visit_order(lanes, Point(-5, 0), Point(-5, 0));
  ASSERT_EQ(flown.size(), 3u);
  EXPECT_NEAR(transit(flown, Point(-5, 0), Point(-5, 0)), brute_force(lanes, {-5, 0}, {-5, 0}),
              1e-12);
}

TEST(VisitOrder, NoPartsNoOrderAndTooManyAreRefused) {
  EXPECT_TRUE(visit_order({}, Point(0, 0), Point(0, 0)).empty());
  const std::vector<Part> many(kMaxOrderedParts + 1, Part{{0, 0}, {1, 0}});
  EXPECT_THROW(visit_order(many, Point(0, 0), Point(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::coverage
