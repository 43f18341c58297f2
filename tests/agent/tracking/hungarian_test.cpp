// The Hungarian assignment equals brute force on random square and rectangular matrices, and
// keeps away from forbidden (infinite) pairs.
#include "agent/tracking/hungarian.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace aerie::tracking {
namespace {

// Least total cost over every assignment of min(rows, cols) pairs.
double brute_force(const Eigen::MatrixXd& c) {
  const bool t = c.rows() > c.cols();
  const Eigen::MatrixXd a = t ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e300;
  do {
    double s = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) s += a(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Hungarian, EqualsBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 10);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
    Eigen::MatrixXd c(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) c(i, j) = std::floor(u(rng));  // ties too
    const std::vector<int> a = hungarian(c);
    double total = 0;
    std::vector<int> used;
    int pairs = 0;
    for (int i = 0; i < rows; ++i) {
      const int j = a[static_cast<std::size_t>(i)];
      if (j < 0) continue;
      EXPECT_EQ(std::count(used.begin(), used.end(), j), 0);
      used.push_back(j);
      total += c(i, j);
      ++pairs;
    }
    EXPECT_EQ(pairs, std::min(rows, cols));
    EXPECT_NEAR(total, brute_force(c), 1e-9) << rows << " x " << cols;
  }
}

TEST(Hungarian, AvoidsForbiddenPairs) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd c(3, 3);
  c << 1, inf, inf, 0.5, inf, inf, inf, inf, 2;
  const std::vector<int> a = hungarian(c);
  // Rows 0 and 1 both want column 0 only: one of them stays unassigned; row 2 takes column 2.
  EXPECT_EQ(a[2], 2);
  EXPECT_EQ((a[0] == 0) + (a[1] == 0), 1);
  EXPECT_EQ((a[0] == -1) + (a[1] == -1), 1);
  EXPECT_EQ(a[1], 0);  // the cheaper of the two
  EXPECT_TRUE(hungarian(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(hungarian(Eigen::MatrixXd(2, 0)), std::vector<int>({-1, -1}));
  Eigen::MatrixXd bad(1, 1);
  bad << std::nan("");
  EXPECT_THROW(hungarian(bad), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::tracking
