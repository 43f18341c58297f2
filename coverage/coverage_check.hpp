// Measured coverage: the union of camera footprints along flown segments, intersected with the
// area to cover, over that area. Exact (CGAL), so a plan's coverage ratio is measured, not assumed.
#pragma once

#include <vector>

#include "coverage/free_area.hpp"
#include "coverage/polygon.hpp"

namespace aerie::coverage {

struct Swath {
  Point a, b;         // [m] [enu] segment flown
  double width = 0;   // [m] camera footprint width across the segment
  double length = 0;  // [m] camera footprint length along the segment
};

// Rectangle covered by a swath: the footprint swept along the segment (the segment thickened by
// width/2 on each side and lengthened by length/2 at each end).
Ring swath_polygon(const Swath& s);

// [0, 1] fraction of `area` inside the union of the swaths.
double coverage_ratio(const FreeArea& area, const std::vector<Swath>& swaths);

}  // namespace aerie::coverage
