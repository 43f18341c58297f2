#include "coverage/segment_check.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace aerie::coverage {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;

Polygon exact_ring(const Ring& r) {
  Polygon p;
  for (const Point& q : r) p.push_back(K::Point_2(q.x(), q.y()));
  return p;
}

// Parameters t in [0, 1] along ab (of direction d, length^2 dd) where it is within `tol` of
// segment pq: an interval, as the segment's line meets the capsule around pq in a convex set.
std::optional<std::pair<double, double>> near_interval(const Point& a, const Point& d, double dd,
                                                       const Point& p, const Point& q, double tol) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto add = [&](double t0, double t1) {
    lo = std::min(lo, t0);
    hi = std::max(hi, t1);
  };
  // The discs around p and q: |a + t d - c|^2 <= tol^2.
  for (const Point& c : {p, q}) {
    const Point w = a - c;
    const double half_b = w.dot(d), cc = w.squaredNorm() - tol * tol;
    const double disc = half_b * half_b - dd * cc;
    if (disc < 0) continue;
    const double root = std::sqrt(disc);
    add((-half_b - root) / dd, (-half_b + root) / dd);
  }
  // The rectangle: along pq in [0, |pq|], across within tol.
  const Point e = q - p;
  const double len = e.norm();
  if (len > 0) {
    const Point u = e / len, n(-u.y(), u.x());
    double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
    auto slab = [&](double x0, double dx, double s_lo, double s_hi) {
      if (std::abs(dx) < 1e-300) return x0 >= s_lo && x0 <= s_hi;
      double r0 = (s_lo - x0) / dx, r1 = (s_hi - x0) / dx;
      if (r0 > r1) std::swap(r0, r1);
      t0 = std::max(t0, r0);
      t1 = std::min(t1, r1);
      return true;
    };
    if (slab((a - p).dot(u), d.dot(u), 0, len) && slab((a - p).dot(n), d.dot(n), -tol, tol) &&
        t0 <= t1)
      add(t0, t1);
  }
  if (lo > hi) return std::nullopt;
  return std::make_pair(lo, hi);
}

// Every point of ab with parameter in [t0, t1] is within `tol` of an edge of `ring`.
bool near_ring(const Point& a, const Point& b, double t0, double t1, const Ring& ring, double tol) {
  const Point d = b - a;
  const double dd = d.squaredNorm();
  std::vector<std::pair<double, double>> iv;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    if (auto x = near_interval(a, d, dd, ring[i], ring[(i + 1) % n], tol)) iv.push_back(*x);
  }
  std::sort(iv.begin(), iv.end());
  double reached = t0;
  for (const auto& [lo, hi] : iv) {
    if (lo > reached) break;
    reached = std::max(reached, hi);
    if (reached >= t1) return true;
  }
  return reached >= t1;
}

// p is farther than `tol` from every edge of `ring`.
bool far_from(const Point& p, const Ring& ring, double tol) {
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    if (distance_to_segment(p, ring[i], ring[(i + 1) % n]) <= tol) return false;
  }
  return true;
}

// Segment ab has a piece on the `wrong` side of `ring` farther than `tol` from its edges.
bool strays(const Point& a, const Point& b, const Ring& ring, CGAL::Bounded_side wrong,
            double tol) {
  const Polygon poly = exact_ring(ring);
  const K::Point_2 ea(a.x(), a.y()), eb(b.x(), b.y());
  if (poly.bounded_side(ea) == wrong && far_from(a, ring, tol)) return true;
  if (poly.bounded_side(eb) == wrong && far_from(b, ring, tol)) return true;
  if (ea == eb) return false;
  const K::Segment_2 s(ea, eb);
  // The points where ab meets the ring: its ends, the ring's vertices on it and proper crossings.
  std::vector<K::Point_2> cuts{ea, eb};
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const K::Point_2& p = poly[i];
    const K::Point_2& q = poly[(i + 1) % n];
    if (s.has_on(p)) cuts.push_back(p);
    const CGAL::Orientation op = CGAL::orientation(ea, eb, p), oq = CGAL::orientation(ea, eb, q);
    if (op == CGAL::COLLINEAR || oq == CGAL::COLLINEAR || op == oq) continue;
    const CGAL::Orientation oa = CGAL::orientation(p, q, ea), ob = CGAL::orientation(p, q, eb);
    if (oa == CGAL::COLLINEAR || ob == CGAL::COLLINEAR || oa == ob) continue;
    // The crossing: ea + t (eb - ea) with t = cross(p - ea, q - p) / cross(eb - ea, q - p).
    const K::Vector_2 d = eb - ea, e = q - p, w = p - ea;
    const K::FT t = (w.x() * e.y() - w.y() * e.x()) / (d.x() * e.y() - d.y() * e.x());
    cuts.push_back(ea + d * t);
  }
  const bool forward = CGAL::compare_xy(ea, eb) == CGAL::SMALLER;
  std::sort(cuts.begin(), cuts.end(), [&](const K::Point_2& u, const K::Point_2& v) {
    return forward ? CGAL::compare_xy(u, v) == CGAL::SMALLER
                   : CGAL::compare_xy(u, v) == CGAL::LARGER;
  });
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  const Point ab = b - a;
  auto param = [&](const K::Point_2& p) {
    const Point q(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
    return (q - a).dot(ab) / ab.squaredNorm();
  };
  for (std::size_t i = 1; i < cuts.size(); ++i) {
    if (poly.bounded_side(CGAL::midpoint(cuts[i - 1], cuts[i])) != wrong) continue;
    if (!near_ring(a, b, param(cuts[i - 1]), param(cuts[i]), ring, tol)) return true;
  }
  return false;
}

}  // namespace

bool segment_enters(const Point& a, const Point& b, const Ring& ring, double tolerance) {
  return strays(a, b, ring, CGAL::ON_BOUNDED_SIDE, tolerance);
}

bool segment_leaves(const Point& a, const Point& b, const Ring& ring, double tolerance) {
  return strays(a, b, ring, CGAL::ON_UNBOUNDED_SIDE, tolerance);
}

bool strictly_inside(const Point& p, const Ring& ring) {
  return exact_ring(ring).bounded_side(K::Point_2(p.x(), p.y())) == CGAL::ON_BOUNDED_SIDE;
}

}  // namespace aerie::coverage
