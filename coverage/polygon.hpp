// Plain polygon value types in the shared `enu` frame, and the few measures every stage needs.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace aerie::coverage {

// A closed ring of points [m] [enu], first point not repeated at the end.
using Ring = std::vector<Eigen::Vector2d>;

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

}  // namespace aerie::coverage
