#include "coverage/visit_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aerie::coverage {

std::vector<Part> visit_order(const std::vector<Part>& parts, const Point& start,
                              const Point& end) {
  const std::size_t m = parts.size();
  if (m == 0) return {};
  if (m > kMaxOrderedParts) {
    throw std::invalid_argument("visit_order: " + std::to_string(m) + " parts, at most " +
                                std::to_string(kMaxOrderedParts));
  }
  // Direction d = 0 flies part i first -> second, d = 1 second -> first.
  auto begin_of = [&](std::size_t i, int d) { return d ? parts[i].second : parts[i].first; };
  auto end_of = [&](std::size_t i, int d) { return d ? parts[i].first : parts[i].second; };
  const std::size_t full = (std::size_t{1} << m) - 1;
  // f[state]: shortest transit over the parts in `mask`, ending with part i flown in direction d;
  // prev[state]: the part and direction before it (i * 2 + d), -1 for the first.
  auto at = [&](std::size_t mask, std::size_t i, int d) { return (mask * m + i) * 2 + d; };
  std::vector<double> f((full + 1) * m * 2, std::numeric_limits<double>::infinity());
  std::vector<int> prev(f.size(), -1);
  for (std::size_t i = 0; i < m; ++i) {
    for (int d = 0; d < 2; ++d) f[at(std::size_t{1} << i, i, d)] = (begin_of(i, d) - start).norm();
  }
  for (std::size_t mask = 1; mask <= full; ++mask) {
    for (std::size_t i = 0; i < m; ++i) {
      if (!(mask >> i & 1)) continue;
      for (int d = 0; d < 2; ++d) {
        const double v = f[at(mask, i, d)];
        if (!std::isfinite(v)) continue;
        for (std::size_t j = 0; j < m; ++j) {
          if (mask >> j & 1) continue;
          for (int e = 0; e < 2; ++e) {
            const double w = v + (begin_of(j, e) - end_of(i, d)).norm();
            const std::size_t to = at(mask | std::size_t{1} << j, j, e);
            if (w < f[to] - 1e-9) {
              f[to] = w;
              prev[to] = static_cast<int>(i * 2 + static_cast<std::size_t>(d));
            }
          }
        }
      }
    }
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t bi = 0;
  int bd = 0;
  for (std::size_t i = 0; i < m; ++i) {
    for (int d = 0; d < 2; ++d) {
      const double v = f[at(full, i, d)] + (end_of(i, d) - end).norm();
      if (v < best - 1e-9) {
        best = v;
        bi = i;
        bd = d;
      }
    }
  }
  std::vector<Part> order;
  for (std::size_t mask = full;;) {
    order.emplace_back(begin_of(bi, bd), end_of(bi, bd));
    const int p = prev[at(mask, bi, bd)];
    mask &= ~(std::size_t{1} << bi);
    if (p < 0) break;
    bi = static_cast<std::size_t>(p) / 2;
    bd = p % 2;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace aerie::coverage
