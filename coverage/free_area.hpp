// The area to cover: the arena minus its holes and keep-out zones, computed exactly (CGAL Boolean
// set operations on an exact-constructions kernel). Keep-outs that touch the boundary become
// notches, overlapping ones merge, interior ones become holes.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "coverage/arena.hpp"
#include "coverage/polygon.hpp"

namespace aerie::coverage {

// An arena or plan request that cannot be planned; the message names the part and the problem.
class PlanError : public InputError {
 public:
  using InputError::InputError;
};

struct FreeArea {
  std::vector<PolygonWithHoles> components;  // [m] [enu], disjoint
  double area_m2 = 0;
};

// Checks every ring of the arena (at least 3 distinct vertices, simple) and computes the free
// area. Keep-outs entirely outside the arena add a warning naming them.
// @throws PlanError for a self-intersecting or degenerate ring, or keep-outs that cover the
//         whole arena.
FreeArea compute_free_area(const Arena& arena, std::vector<std::string>* warnings = nullptr);

// `area` minus `removed` (e.g. what was already covered), exactly. Components smaller than
// `min_area_m2` are dropped.
FreeArea subtract(const FreeArea& area, const std::vector<Ring>& removed,
                  double min_area_m2 = 1e-6);

}  // namespace aerie::coverage
