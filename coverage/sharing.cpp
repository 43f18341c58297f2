#include "coverage/sharing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerie::coverage {
namespace {

// The part of convex `piece` on the low side (dot(x, axis) <= t) and the rest.
std::pair<Ring, Ring> split_at(const Ring& piece, const Point& along, double t) {
  const Point axis(-along.y(), along.x());
  return {clip_left(piece, axis * t, -along), clip_left(piece, axis * t, along)};
}

// Splits `piece` across `axis` (perpendicular to `along`) so that the first part has `need` m^2,
// taken from the side nearer `near`.
std::pair<Ring, Ring> split_area(const Ring& piece, const Point& along, double need,
                                 const Point& near) {
  const Point axis(-along.y(), along.x());
  const auto [lo, hi] = extent_along(piece, axis);
  auto low_area = [&](double t) {
    const Ring r = split_at(piece, along, t).first;
    return r.empty() ? 0.0 : std::abs(signed_area(r));
  };
  const double total = std::abs(signed_area(piece));
  auto solve = [&](double target) {
    double a = lo, b = hi;
    for (int i = 0; i < 48; ++i) {
      const double m = (a + b) / 2;
      (low_area(m) < target ? a : b) = m;
    }
    return (a + b) / 2;
  };
  const bool low_first = near.dot(axis) <= (lo + hi) / 2;
  const double t = solve(low_first ? need : total - need);
  auto [low, high] = split_at(piece, along, t);
  return low_first ? std::make_pair(low, high) : std::make_pair(high, low);
}

}  // namespace

Piece make_piece(Ring r) {
  Piece p;
  p.area = std::abs(signed_area(r));
  p.center = centroid(r);
  p.ring = std::move(r);
  return p;
}

std::vector<std::size_t> visiting_order(const std::vector<Piece>& pieces, const Point& start) {
  const std::size_t n = pieces.size();
  std::vector<std::size_t> order;
  std::vector<char> used(n, 0);
  Point at = start;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i] && (pieces[i].center - at).norm() < bd) {
        bd = (pieces[i].center - at).norm();
        best = i;
      }
    }
    used[best] = 1;
    order.push_back(best);
    at = pieces[best].center;
  }
  auto pos = [&](std::size_t k) { return k == 0 ? start : pieces[order[k - 1]].center; };
  bool improved = true;
  for (int round = 0; improved && round < 50; ++round) {
    improved = false;
    for (std::size_t i = 1; i + 1 <= n; ++i) {
      for (std::size_t j = i + 1; j <= n; ++j) {
        // Reverse order[i-1 .. j-1]: edges (pos(i-1), pos(i)) and (pos(j), pos(j+1)).
        const Point a = pos(i - 1), b = pos(i), c = pos(j);
        const double before = (b - a).norm() + (j < n ? (pieces[order[j]].center - c).norm() : 0);
        const double after = (c - a).norm() + (j < n ? (pieces[order[j]].center - b).norm() : 0);
        if (after < before - 1e-9) {
          std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i - 1),
                       order.begin() + static_cast<std::ptrdiff_t>(j));
          improved = true;
        }
      }
    }
  }
  return order;
}

std::vector<std::vector<Ring>> share_in_order(
    const std::vector<Piece>& ordered, const std::vector<double>& fractions,
    const std::vector<Point>& group_starts, const std::function<Point(const Ring&)>& direction_of) {
  double total = 0;
  for (const Piece& p : ordered) total += p.area;
  std::vector<std::vector<Ring>> groups(fractions.size());
  std::vector<Ring> queue;
  for (auto it = ordered.rbegin(); it != ordered.rend(); ++it) queue.push_back(it->ring);
  const double min_part = 1e-3 * total / static_cast<double>(fractions.size());
  for (std::size_t g = 0; g < fractions.size(); ++g) {
    const bool last = g + 1 == fractions.size();
    double need = fractions[g] * total;
    Point near = group_starts[g];
    while (!queue.empty()) {
      Ring r = std::move(queue.back());
      queue.pop_back();
      const double a = std::abs(signed_area(r));
      if (last || a <= need + min_part) {
        need -= a;
        near = centroid(r);
        groups[g].push_back(std::move(r));
        if (!last && need <= min_part) break;
        continue;
      }
      if (need <= min_part) {
        queue.push_back(std::move(r));
        break;
      }
      auto [mine, rest] = split_area(r, direction_of(r), need, near);
      if (!mine.empty()) groups[g].push_back(std::move(mine));
      if (!rest.empty()) queue.push_back(std::move(rest));
      break;
    }
  }
  return groups;
}

std::vector<std::vector<Ring>> share_in_bands(const std::vector<Piece>& pieces, const Point& along,
                                              const std::vector<double>& fractions) {
  const Point axis(-along.y(), along.x());
  double lo = INFINITY, hi = -INFINITY, total = 0;
  for (const Piece& p : pieces) {
    const auto [a, b] = extent_along(p.ring, axis);
    lo = std::min(lo, a);
    hi = std::max(hi, b);
    total += p.area;
  }
  std::vector<std::pair<double, double>> extents;
  for (const Piece& p : pieces) extents.push_back(extent_along(p.ring, axis));
  auto below = [&](double t) {
    double a = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (t <= extents[i].first) continue;
      if (t >= extents[i].second) {
        a += pieces[i].area;
        continue;
      }
      const Ring r = split_at(pieces[i].ring, along, t).first;
      if (!r.empty()) a += std::abs(signed_area(r));
    }
    return a;
  };
  std::vector<double> cuts{lo - 1};
  double acc = 0;
  for (std::size_t g = 0; g + 1 < fractions.size(); ++g) {
    acc += fractions[g] * total;
    double a = cuts.back() < lo ? lo : cuts.back(), b = hi;
    for (int i = 0; i < 48; ++i) {
      const double m = (a + b) / 2;
      (below(m) < acc ? a : b) = m;
    }
    cuts.push_back((a + b) / 2);
  }
  cuts.push_back(hi + 1);
  std::vector<std::vector<Ring>> groups(fractions.size());
  for (const Piece& p : pieces) {
    Ring rest = p.ring;
    for (std::size_t g = 0; g < fractions.size() && !rest.empty(); ++g) {
      auto [low, high] = split_at(rest, along, cuts[g + 1]);
      if (!low.empty() && std::abs(signed_area(low)) > 1e-9) groups[g].push_back(std::move(low));
      rest = std::move(high);
    }
  }
  return groups;
}

}  // namespace aerie::coverage
