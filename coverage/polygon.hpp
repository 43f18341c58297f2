// Plain polygon value types in the shared `enu` frame, and the double-precision geometry every
// stage of the planner needs. Exact (CGAL) geometry lives in free_area.cpp, decomposition.cpp and
// coverage_check.cpp only.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace aerie::coverage {

using Point = Eigen::Vector2d;  // [m] [enu] east, north

// A closed ring of points, first point not repeated at the end.
using Ring = std::vector<Point>;

// A polygon with holes: counter-clockwise outer ring, clockwise holes.
struct PolygonWithHoles {
  Ring outer;
  std::vector<Ring> holes;
};

// [m^2] positive for counter-clockwise rings (shoelace formula).
double signed_area(const Ring& ring);

// [m^2] outer area minus the holes' areas.
double area(const PolygonWithHoles& polygon);

// Reverses `ring` if its orientation is not the wanted one.
void orient(Ring& ring, bool counter_clockwise);

// Area centroid of a ring with non-zero area.
Point centroid(const Ring& ring);

// Twice the signed area of triangle (a, b, c): > 0 when c is left of a->b.
inline double cross(const Point& a, const Point& b, const Point& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// True when the counter-clockwise ring turns left (or goes straight) at every vertex.
// `tolerance` [m] is the distance a vertex may lie on the wrong side of its neighbours' chord.
bool is_convex(const Ring& ring, double tolerance = 1e-9);

// True when no two edges of the ring meet except neighbours at their shared vertex.
bool is_simple(const Ring& ring);

// Convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
Ring convex_hull(std::vector<Point> points);

// Removes vertices closer than `tolerance` [m] to the line through their neighbours.
Ring remove_collinear(const Ring& ring, double tolerance = 1e-9);

// Part of the convex ring on the left of the directed line through `p` with direction `d`
// (Sutherland-Hodgman against one half-plane). Empty when nothing is left.
Ring clip_left(const Ring& convex, const Point& p, const Point& d);

// Whether point p is inside or on the boundary (within `tolerance` [m]) of a ring.
bool in_ring(const Ring& ring, const Point& p, double tolerance = 1e-9);

// Distance from p to segment ab.
double distance_to_segment(const Point& p, const Point& a, const Point& b);

// True when the interiors of two convex rings are disjoint (separating axis test on the edge
// normals, with `tolerance` [m] of allowed overlap).
bool convex_interiors_disjoint(const Ring& a, const Ring& b, double tolerance = 1e-7);

// Axis-aligned bounding box [m] [enu], for cheap rejection before exact tests.
struct Box {
  double x0, y0, x1, y1;
  // p lies in the box grown by `tol`.
  bool near(const Point& p, double tol) const {
    return p.x() >= x0 - tol && p.x() <= x1 + tol && p.y() >= y0 - tol && p.y() <= y1 + tol;
  }
  // The box of segment ab meets this box grown by `tol`.
  bool meets(const Point& a, const Point& b, double tol) const {
    return std::max(a.x(), b.x()) >= x0 - tol && std::min(a.x(), b.x()) <= x1 + tol &&
           std::max(a.y(), b.y()) >= y0 - tol && std::min(a.y(), b.y()) <= y1 + tol;
  }
  // The two boxes overlap or touch, within `tol`.
  bool touches(const Box& o, double tol) const {
    return x0 <= o.x1 + tol && o.x0 <= x1 + tol && y0 <= o.y1 + tol && o.y0 <= y1 + tol;
  }
};
Box box_of(const Ring& ring);

// Smallest and largest value of dot(point, axis) over the ring.
std::pair<double, double> extent_along(const Ring& ring, const Point& axis);

}  // namespace aerie::coverage
