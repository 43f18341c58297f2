#include "coverage/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerie::coverage {

double signed_area(const Ring& ring) {
  double twice = 0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return twice / 2;
}

double area(const PolygonWithHoles& polygon) {
  double a = std::abs(signed_area(polygon.outer));
  for (const Ring& h : polygon.holes) a -= std::abs(signed_area(h));
  return a;
}

void orient(Ring& ring, bool counter_clockwise) {
  if ((signed_area(ring) > 0) != counter_clockwise) std::reverse(ring.begin(), ring.end());
}

Point centroid(const Ring& ring) {
  // Relative to the first vertex, for precision far from the origin.
  const Point o = ring.front();
  double a2 = 0;
  Point c = Point::Zero();
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point p = ring[i] - o;
    const Point q = ring[(i + 1) % n] - o;
    const double w = p.x() * q.y() - q.x() * p.y();
    a2 += w;
    c += (p + q) * w;
  }
  return o + c / (3 * a2);
}

bool is_convex(const Ring& ring, double tolerance) {
  const std::size_t n = ring.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = ring[(i + n - 1) % n];
    const Point& b = ring[i];
    const Point& c = ring[(i + 1) % n];
    const double len = (c - a).norm();
    if (len == 0) return false;
    if (cross(a, c, b) / len > tolerance) return false;  // b right of a->c: a reflex turn
  }
  return signed_area(ring) > 0;
}

bool is_simple(const Ring& ring) {
  const std::size_t n = ring.size();
  auto sign = [](double v) { return (v > 0) - (v < 0); };
  auto on = [](const Point& a, const Point& b, const Point& p) {
    return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
  };
  auto meet = [&](const Point& a, const Point& b, const Point& c, const Point& d) {
    const int d1 = sign(cross(c, d, a)), d2 = sign(cross(c, d, b));
    const int d3 = sign(cross(a, b, c)), d4 = sign(cross(a, b, d));
    if (d1 != d2 && d3 != d4 && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0) return true;
    return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) ||
           (d4 == 0 && on(a, b, d));
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (meet(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n])) return false;
    }
  }
  return true;
}

Ring convex_hull(std::vector<Point> pts) {
  std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Ring hull(2 * pts.size());
  std::size_t k = 0;
  for (const Point& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

namespace {

// remove_collinear() in place.
void drop_collinear(Ring& out, double tolerance) {
  bool changed = true;
  while (changed && out.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < out.size() && out.size() > 3; ++i) {
      const std::size_t n = out.size();
      const Point& a = out[(i + n - 1) % n];
      const Point& c = out[(i + 1) % n];
      if (distance_to_segment(out[i], a, c) <= tolerance || (out[i] - a).norm() <= tolerance) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        --i;
      }
    }
  }
}

}  // namespace

Ring remove_collinear(const Ring& ring, double tolerance) {
  Ring out = ring;
  drop_collinear(out, tolerance);
  return out;
}

Ring clip_left(const Ring& convex, const Point& p, const Point& d) {
  Ring out;
  const std::size_t n = convex.size();
  out.reserve(n + 1);  // a half-plane adds at most one vertex to a convex ring
  auto side = [&](const Point& q) { return d.x() * (q.y() - p.y()) - d.y() * (q.x() - p.x()); };
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = convex[i];
    const Point& b = convex[(i + 1) % n];
    const double sa = side(a), sb = side(b);
    if (sa >= 0) out.push_back(a);
    if ((sa >= 0) != (sb >= 0)) {
      const double t = sa / (sa - sb);
      out.push_back(a + t * (b - a));
    }
  }
  drop_collinear(out, 1e-12);
  if (out.size() < 3 || std::abs(signed_area(out)) < 1e-12) return {};
  return out;
}

double distance_to_segment(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool in_ring(const Ring& ring, const Point& p, double tolerance) {
  bool inside = false;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % n];
    // The distance only matters near the edge: a box test first.
    if (p.x() >= std::min(a.x(), b.x()) - tolerance &&
        p.x() <= std::max(a.x(), b.x()) + tolerance &&
        p.y() >= std::min(a.y(), b.y()) - tolerance &&
        p.y() <= std::max(a.y(), b.y()) + tolerance && distance_to_segment(p, a, b) <= tolerance) {
      return true;
    }
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x()) inside = !inside;
    }
  }
  return inside;
}

Box box_of(const Ring& r) {
  Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Point& p : r) {
    b.x0 = std::min(b.x0, p.x());
    b.y0 = std::min(b.y0, p.y());
    b.x1 = std::max(b.x1, p.x());
    b.y1 = std::max(b.y1, p.y());
  }
  return b;
}

std::pair<double, double> extent_along(const Ring& ring, const Point& axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Point& p : ring) {
    const double v = p.dot(axis);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo, hi};
}

bool convex_interiors_disjoint(const Ring& a, const Ring& b, double tolerance) {
  auto separated_by_edges_of = [&](const Ring& r) {
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      const Point e = r[(i + 1) % n] - r[i];
      const double len = e.norm();
      if (len == 0) continue;
      const Point normal(e.y() / len, -e.x() / len);
      const auto [alo, ahi] = extent_along(a, normal);
      const auto [blo, bhi] = extent_along(b, normal);
      if (ahi <= blo + tolerance || bhi <= alo + tolerance) return true;
    }
    return false;
  };
  return separated_by_edges_of(a) || separated_by_edges_of(b);
}

}  // namespace aerie::coverage
