#include "coverage/lanes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace aerie::coverage {
namespace {

constexpr double kInf = 1e300;
// [lane spacings] how far a cut short of a gap in a lane moves into it (see share_lanes())
constexpr double kSnap = 1;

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

// Across-offsets of the part of strip k only lane k sees (clipped to the strip).
std::pair<double, double> core_band(const LaneGrid& g, int k) {
  auto [lo, hi] = strip_edges(g, k);
  if (g.swath > 0) {
    if (k > 0) lo = std::max(lo, g.lane(k - 1) + g.swath / 2);
    if (k + 1 < g.count) hi = std::min(hi, g.lane(k + 1) - g.swath / 2);
  }
  return {lo, std::max(lo, hi)};
}

// Along-extent of the pieces' part with across-offset in [v_lo, v_hi] and along in [a_lo, a_hi].
std::optional<std::pair<double, double>> extent_in(const std::vector<Ring>& pieces,
                                                   const LaneGrid& g, double v_lo, double v_hi,
                                                   double a_lo, double a_hi) {
  if (v_hi - v_lo < 1e-9 || a_hi - a_lo < 1e-9) return std::nullopt;
  double lo = kInf, hi = -kInf;
  for (const Ring& piece : pieces) {
    const auto [p_lo, p_hi] = extent_along(piece, g.across);
    if (p_hi <= v_lo || p_lo >= v_hi) continue;
    const Ring strip = clip_box(piece, g, v_lo, v_hi, a_lo, a_hi);
    if (strip.size() < 3 || std::abs(signed_area(strip)) < 1e-9) continue;
    const auto [alo, ahi] = extent_along(strip, g.along);
    lo = std::min(lo, alo);
    hi = std::max(hi, ahi);
  }
  if (lo > hi) return std::nullopt;
  return std::make_pair(lo, hi);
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
  double lo = kInf, hi = -kInf;  // along-extent of what the lane must see
  auto add = [&](const std::optional<std::pair<double, double>>& e) {
    if (!e) return;
    lo = std::min(lo, e->first);
    hi = std::max(hi, e->second);
  };
  if (g.core.empty()) {
    add(extent_in(pieces, g, v_lo, v_hi, s.lo, s.hi));
  } else {
    const auto [c_lo, c_hi] = core_band(g, s.lane);
    add(extent_in(pieces, g, c_lo, c_hi, s.lo, s.hi));
    // The strip's parts beside the neighbours, where a neighbour's core does not reach.
    auto side = [&](double b_lo, double b_hi, int nb) {
      if (b_hi - b_lo < 1e-9) return;
      // Along-extents of the band's convex parts; a part meets an along-range over the overlap
      // of the two.
      std::vector<std::pair<double, double>> ext;
      for (const Ring& piece : pieces) {
        const auto [p_lo, p_hi] = extent_along(piece, g.across);
        if (p_hi <= b_lo || p_lo >= b_hi) continue;
        const Ring strip = clip_box(piece, g, b_lo, b_hi, s.lo, s.hi);
        if (strip.size() < 3 || std::abs(signed_area(strip)) < 1e-9) continue;
        ext.push_back(extent_along(strip, g.along));
      }
      if (ext.empty()) return;
      auto uncovered = [&](double x0, double x1) {
        for (const auto& [e_lo, e_hi] : ext) {
          const double a = std::max(e_lo, x0), b = std::min(e_hi, x1);
          if (b - a > 1e-9) add(std::make_pair(a, b));
        }
      };
      double from = -kInf;
      for (const auto& [n_lo, n_hi] : g.core[static_cast<std::size_t>(nb)]) {
        uncovered(from, n_lo);
        from = n_hi;
      }
      uncovered(from, kInf);
    };
    if (s.lane > 0) side(v_lo, std::min(c_lo, v_hi), s.lane - 1);
    if (s.lane + 1 < g.count) side(std::max(c_hi, v_lo), v_hi, s.lane + 1);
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

std::vector<std::pair<double, double>> lane_gaps(const LaneGrid& g, int k) {
  std::vector<std::pair<double, double>> out;
  if (g.core.empty()) return out;
  const auto& core = g.core[static_cast<std::size_t>(k)];
  for (std::size_t c = 0; c + 1 < core.size(); ++c)
    out.emplace_back(core[c].second, core[c + 1].first);
  return out;
}

void place_lanes(LaneGrid& g, const std::vector<Ring>& pieces, double swath, double d_max) {
  const double e = (swath - g.spacing) / 2;
  if (g.count < 2 || e < 1e-3) return;
  constexpr int kM = 3;  // shifts -e, 0, e; index kM: no neighbour
  auto shift = [&](int i) { return e * (i - 1); };
  const std::size_t n = static_cast<std::size_t>(g.count);
  g.swath = swath;
  // cost[k][a][c]: along-extent of lane k's core with lane k-1 shifted a, lane k+1 shifted c.
  std::vector<std::array<std::array<double, kM + 1>, kM + 1>> cost(n);
  LaneGrid t = g;
  t.shift.assign(n, 0.0);
  for (int k = 0; k < g.count; ++k) {
    // The pieces' parts in strip k, clipped once; a core band is clipped from them.
    const auto [v_lo, v_hi] = strip_edges(g, k);
    std::vector<Ring> in_strip;
    for (const Ring& piece : pieces) {
      const auto [p_lo, p_hi] = extent_along(piece, g.across);
      if (p_hi <= v_lo || p_lo >= v_hi) continue;
      Ring r = clip_box(piece, g, v_lo, v_hi, -kInf, kInf);
      if (r.size() >= 3 && std::abs(signed_area(r)) >= 1e-9) in_strip.push_back(std::move(r));
    }
    for (int a = 0; a <= kM; ++a) {
      for (int c = 0; c <= kM; ++c) {
        double& out = cost[static_cast<std::size_t>(k)][a][c];
        out = kInf;
        if ((k == 0) != (a == kM) || (k + 1 == g.count) != (c == kM)) continue;
        if (k > 0) t.shift[static_cast<std::size_t>(k) - 1] = shift(a);
        if (k + 1 < g.count) t.shift[static_cast<std::size_t>(k) + 1] = shift(c);
        const auto [c_lo, c_hi] = core_band(t, k);
        const auto ex =
            c_hi - c_lo < 1e-9 ? std::nullopt : extent_in(in_strip, t, c_lo, c_hi, -kInf, kInf);
        out = ex ? ex->second - ex->first : 0.0;
      }
    }
  }
  auto fits = [&](int a, int b) {  // lane k shifted a, lane k+1 shifted b
    const double gap = g.spacing + shift(b) - shift(a);
    return gap <= d_max + 1e-9 && gap >= g.spacing / 4;
  };
  // f[a][b]: least cost of the lanes before k, lane k-1 shifted a, lane k shifted b.
  using Table = std::array<std::array<double, kM + 1>, kM + 1>;
  auto blank = [] {
    Table x;
    for (auto& row : x) row.fill(kInf);
    return x;
  };
  std::vector<Table> f(n, blank());
  std::vector<std::array<std::array<int, kM + 1>, kM + 1>> from(n);
  for (int b = 0; b < kM; ++b) f[0][kM][b] = 1e-6 * std::abs(shift(b));
  for (std::size_t k = 1; k < n; ++k) {
    for (int a = 0; a < kM; ++a) {
      for (int b = 0; b < kM; ++b) {
        if (!fits(a, b)) continue;
        for (int z = 0; z <= kM; ++z) {
          if (f[k - 1][z][a] >= kInf) continue;
          const double v = f[k - 1][z][a] + cost[k - 1][z][b] + 1e-6 * std::abs(shift(b));
          if (v < f[k][a][b]) {
            f[k][a][b] = v;
            from[k][a][b] = z;
          }
        }
      }
    }
  }
  double best = kInf;
  int ba = 0, bb = 1;
  for (int a = 0; a < kM; ++a) {
    for (int b = 0; b < kM; ++b) {
      if (f[n - 1][a][b] >= kInf) continue;
      const double v = f[n - 1][a][b] + cost[n - 1][a][kM];
      if (v < best) {
        best = v;
        ba = a;
        bb = b;
      }
    }
  }
  if (best >= kInf) return;
  g.shift.assign(n, 0.0);
  for (std::size_t k = n - 1;; --k) {
    g.shift[k] = shift(bb);
    if (k == 0) break;
    const int z = from[k][ba][bb];
    bb = ba;
    ba = z;
  }
  // The along-intervals of each lane's core, overlapping piece extents merged.
  g.core.assign(n, {});
  for (int k = 0; k < g.count; ++k) {
    const auto [c_lo, c_hi] = core_band(g, k);
    std::vector<std::pair<double, double>> iv;
    if (c_hi - c_lo > 1e-9) {
      for (const Ring& piece : pieces) {
        const Ring strip = clip_box(piece, g, c_lo, c_hi, -kInf, kInf);
        if (strip.size() < 3 || std::abs(signed_area(strip)) < 1e-9) continue;
        iv.push_back(extent_along(strip, g.along));
      }
    }
    std::sort(iv.begin(), iv.end());
    auto& out = g.core[static_cast<std::size_t>(k)];
    for (const auto& p : iv) {
      if (!out.empty() && p.first <= out.back().second + 1e-9) {
        out.back().second = std::max(out.back().second, p.second);
      } else {
        out.push_back(p);
      }
    }
  }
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
    struct Cut {
      std::size_t grp;
      double a0, a1;
    };
    std::vector<Cut> cuts;
    double pos = 0;  // fraction of the range from the near end
    for (std::size_t j = 0; j < parts.size(); ++j) {
      const double f0 = pos, f1 = j + 1 == parts.size() ? 1.0 : pos + parts[j].second;
      pos = f1;
      double a0 = near_low ? p.lo + f0 * (p.hi - p.lo) : p.hi - f1 * (p.hi - p.lo);
      double a1 = near_low ? p.lo + f1 * (p.hi - p.lo) : p.hi - f0 * (p.hi - p.lo);
      if (near_low ? f0 <= 0 : f1 >= 1) a0 = -kInf;  // the outermost sections own the ends
      if (near_low ? f1 >= 1 : f0 <= 0) a1 = kInf;
      cuts.push_back({parts[j].first, a0, a1});
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.a0 < b.a0; });
    for (int k = p.first; k <= p.last; ++k) {
      // A cut just short of a gap in what lane k alone sees (an obstacle across it) moves into
      // the gap: else the far group would fly a short stretch beside the obstacle and back.
      std::vector<double> at;  // the cuts of lane k, in along order
      for (std::size_t j = 0; j + 1 < cuts.size(); ++j) {
        double x = cuts[j].a1;
        if (!g.core.empty()) {
          const auto& core = g.core[static_cast<std::size_t>(k)];
          for (std::size_t c = 0; c + 1 < core.size(); ++c) {
            const double gap_lo = core[c].second, gap_hi = core[c + 1].first;
            if (x > gap_lo - kSnap * g.spacing && x < gap_lo) x = gap_lo;
            if (x < gap_hi + kSnap * g.spacing && x > gap_hi) x = gap_hi;
          }
        }
        if (!at.empty()) x = std::max(x, at.back());
        at.push_back(x);
      }
      const auto [sv_lo, sv_hi] = strip_edges(g, k);
      for (std::size_t j = 0; j < cuts.size(); ++j) {
        const double a0 = j == 0 ? -kInf : at[j - 1], a1 = j + 1 == cuts.size() ? kInf : at[j];
        if (a1 - a0 <= 1e-9) continue;
        out[cuts[j].grp].sections.push_back({k, a0, a1});
        boxes[cuts[j].grp].push_back({sv_lo, sv_hi, a0, a1});
      }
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
