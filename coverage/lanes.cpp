#include "coverage/lanes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerie::coverage {
namespace {

constexpr double kInf = 1e300;

// Across-offsets of strip k's edges; the outermost strips reach a metre further out, so that
// clipping with them keeps every piece whole.
std::pair<double, double> strip_edges(const LaneGrid& g, int k) {
  return {k == 0 ? g.edge(0) - 1 : g.edge(k),
          k + 1 == g.count ? g.edge(g.count) + 1 : g.edge(k + 1)};
}

// The part of convex `ring` with across-offset in [v_lo, v_hi] and along-offset in [a_lo, a_hi].
Ring clip_box(const Ring& ring, const LaneGrid& g, double v_lo, double v_hi, double a_lo,
              double a_hi) {
  Ring r = clip_left(ring, g.across * v_lo, g.along);
  if (!r.empty()) r = clip_left(r, g.across * v_hi, -g.along);
  if (!r.empty() && a_lo > -kInf) r = clip_left(r, g.along * a_lo, -g.across);
  if (!r.empty() && a_hi < kInf) r = clip_left(r, g.along * a_hi, g.across);
  return r;
}

// Nearest point on the edges of `ring` to p.
Point nearest_on_ring(const Ring& ring, const Point& p) {
  Point best = ring.front();
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % n];
    const Point ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const Point q = a + ab * t;
    if ((q - p).squaredNorm() < bd) {
      bd = (q - p).squaredNorm();
      best = q;
    }
  }
  return best;
}

std::optional<Point> nearest_free(const Point& p, const FreeSpace& space, double max_shift) {
  Point q = p;
  for (int i = 0; i < 3 && !space.contains(q); ++i) {
    if (!in_ring(space.boundary(), q, 1e-6)) {
      q = nearest_on_ring(space.boundary(), q);
    } else if (auto o = space.obstacle_at(q)) {
      q = nearest_on_ring(space.obstacles()[*o], q);
    }
  }
  if (!space.contains(q) || (q - p).norm() > max_shift) return std::nullopt;
  return q;
}

// Parameters t in (0, 1) where segment ab crosses an edge of `ring`.
void crossings(const Point& a, const Point& b, const Ring& ring, std::vector<double>& ts) {
  const Point d = b - a;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point& p = ring[i];
    const Point e = ring[(i + 1) % n] - p;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Point w = p - a;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 0 && t < 1 && u >= -1e-12 && u <= 1 + 1e-12) ts.push_back(t);
  }
}

}  // namespace

LaneGrid lane_grid(const std::vector<Ring>& pieces, const Point& along, double d_max) {
  LaneGrid g;
  g.along = along.normalized();
  g.across = Point(-g.along.y(), g.along.x());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Ring& r : pieces) {
    const auto [a, b] = extent_along(r, g.across);
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  if (!(hi > lo)) return g;
  g.v0 = lo;
  g.count = std::max(1, static_cast<int>(std::ceil((hi - lo) / d_max - 1e-9)));
  g.spacing = (hi - lo) / g.count;
  return g;
}

std::optional<std::pair<double, double>> lane_interval(const std::vector<Ring>& pieces,
                                                       const LaneGrid& g, const LaneSection& s,
                                                       double reach) {
  const auto [v_lo, v_hi] = strip_edges(g, s.lane);
  double lo = kInf, hi = -kInf;  // along-extent of the strip's part of the pieces
  for (const Ring& piece : pieces) {
    const auto [p_lo, p_hi] = extent_along(piece, g.across);
    if (p_hi <= v_lo || p_lo >= v_hi) continue;
    const Ring strip = clip_box(piece, g, v_lo, v_hi, s.lo, s.hi);
    if (strip.size() < 3 || std::abs(signed_area(strip)) < 1e-9) continue;
    const auto [alo, ahi] = extent_along(strip, g.along);
    lo = std::min(lo, alo);
    hi = std::max(hi, ahi);
  }
  if (lo > hi) return std::nullopt;
  double from = lo + reach, to = hi - reach;  // the footprint sees `reach` beyond the ends
  if (to - from < 0.1) {  // a lane too short to fly: a short hop over its middle
    const double m = (lo + hi) / 2;
    from = m - 0.05;
    to = m + 0.05;
  }
  return std::make_pair(from, to);
}

std::vector<std::optional<std::pair<double, double>>> whole_lanes(const std::vector<Ring>& pieces,
                                                                  const LaneGrid& g, double reach) {
  std::vector<std::optional<std::pair<double, double>>> out;
  for (int k = 0; k < g.count; ++k) out.push_back(lane_interval(pieces, g, LaneSection{k}, reach));
  return out;
}

std::vector<LaneShare> share_lanes(
    const LaneGrid& g, const std::vector<Ring>& pieces, const std::vector<double>& fractions,
    const Point& launch, const std::vector<std::optional<std::pair<double, double>>>& whole) {
  const std::size_t n = fractions.size();
  std::vector<LaneShare> out(n);
  if (g.count == 0 || n == 0) return out;
  // Pairs of lanes, their along-range and their flying length (a metre per stop).
  struct Pair {
    int first, last;
    double lo = kInf, hi = -kInf, work = 0;
  };
  std::vector<Pair> pairs;
  double total = 0;
  for (int k = 0; k < g.count; k += 2) {
    Pair p{k, std::min(k + 1, g.count - 1)};
    for (int j = p.first; j <= p.last; ++j) {
      if (const auto& iv = whole[static_cast<std::size_t>(j)]) {
        p.lo = std::min(p.lo, iv->first);
        p.hi = std::max(p.hi, iv->second);
        p.work += iv->second - iv->first + 2;
      }
    }
    if (p.last > p.first && p.lo <= p.hi) p.work += g.spacing;  // the turn
    total += p.work;
    pairs.push_back(p);
  }
  std::vector<double> bounds{0};  // cumulative work where each group's share ends
  for (std::size_t i = 0; i < n; ++i) bounds.push_back(bounds.back() + fractions[i] * total);
  bounds.back() = total;

  const double launch_across = launch.dot(g.across), launch_along = launch.dot(g.along);
  // Boxes (across-range, along-range) each group owns, for its regions.
  struct Box2 {
    double v_lo, v_hi, a_lo, a_hi;
  };
  std::vector<std::vector<Box2>> boxes(n);
  double at = 0;
  for (const Pair& p : pairs) {
    const double p0 = at, p1 = at + p.work;
    at = p1;
    std::vector<std::pair<std::size_t, double>> parts;  // group, share of the pair
    for (std::size_t i = 0; i < n; ++i) {
      const double o = std::min(p1, bounds[i + 1]) - std::max(p0, bounds[i]);
      if (o > 1e-9 * std::max(1.0, p.work) ||
          (p.work <= 0 && p0 >= bounds[i] && p0 < bounds[i + 1]))
        parts.emplace_back(i, p.work > 0 ? o / p.work : 1.0);
    }
    if (parts.empty()) parts.emplace_back(n - 1, 1.0);
    const double v_lo = strip_edges(g, p.first).first, v_hi = strip_edges(g, p.last).second;
    if (parts.size() == 1) {
      for (int k = p.first; k <= p.last; ++k) out[parts[0].first].sections.push_back({k});
      boxes[parts[0].first].push_back({v_lo, v_hi, -kInf, kInf});
      continue;
    }
    // Cut across its length: sections in order from the end nearer the launch.
    const bool lower_near = (g.edge(p.first) + g.edge(p.last + 1)) / 2 < launch_across;
    if (!lower_near) std::reverse(parts.begin(), parts.end());
    const bool near_low = launch_along <= (p.lo + p.hi) / 2;
    double pos = 0;  // fraction of the range from the near end
    for (std::size_t j = 0; j < parts.size(); ++j) {
      const double f0 = pos, f1 = j + 1 == parts.size() ? 1.0 : pos + parts[j].second;
      pos = f1;
      double a0 = near_low ? p.lo + f0 * (p.hi - p.lo) : p.hi - f1 * (p.hi - p.lo);
      double a1 = near_low ? p.lo + f1 * (p.hi - p.lo) : p.hi - f0 * (p.hi - p.lo);
      if (near_low ? f0 <= 0 : f1 >= 1) a0 = -kInf;  // the outermost sections own the ends
      if (near_low ? f1 >= 1 : f0 <= 0) a1 = kInf;
      const std::size_t grp = parts[j].first;
      for (int k = p.first; k <= p.last; ++k) out[grp].sections.push_back({k, a0, a1});
      boxes[grp].push_back({v_lo, v_hi, a0, a1});
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(out[i].sections.begin(), out[i].sections.end(),
              [](const LaneSection& a, const LaneSection& b) { return a.lane < b.lane; });
    // Neighbouring whole-length boxes become one band.
    std::vector<Box2> merged;
    for (const Box2& b : boxes[i]) {
      if (!merged.empty() && merged.back().a_lo <= -kInf && merged.back().a_hi >= kInf &&
          b.a_lo <= -kInf && b.a_hi >= kInf && std::abs(merged.back().v_hi - b.v_lo) < 1e-9) {
        merged.back().v_hi = b.v_hi;
      } else {
        merged.push_back(b);
      }
    }
    for (const Box2& b : merged) {
      for (const Ring& piece : pieces) {
        Ring r = clip_box(piece, g, b.v_lo, b.v_hi, b.a_lo, b.a_hi);
        if (r.size() >= 3 && std::abs(signed_area(r)) > 1e-9)
          out[i].regions.push_back(std::move(r));
      }
    }
  }
  return out;
}

std::vector<Point> lane_waypoints(const Point& a, const Point& b, const FreeSpace& space,
                                  double max_shift) {
  std::vector<double> ts{0, 1};
  crossings(a, b, space.boundary(), ts);
  for (const Ring& o : space.obstacles()) crossings(a, b, o, ts);
  std::sort(ts.begin(), ts.end());
  std::vector<Point> out;
  auto add = [&](const Point& p) {
    if (out.empty() || (out.back() - p).norm() > 1e-9) out.push_back(p);
  };
  if (!space.contains(a)) {
    if (auto q = nearest_free(a, space, max_shift)) add(*q);
  }
  bool in_run = false;
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] - ts[i] < 1e-12) continue;
    const bool free = space.contains(a + (b - a) * ((ts[i] + ts[i + 1]) / 2));
    if (free && !in_run) add(a + (b - a) * ts[i]);
    if (!free && in_run) add(a + (b - a) * ts[i]);
    in_run = free;
  }
  if (in_run) add(b);
  if (!space.contains(b)) {
    if (auto q = nearest_free(b, space, max_shift)) add(*q);
  }
  return out;
}

}  // namespace aerie::coverage
