// Exact segment tests for checking a plan's legs against the arena, independent of the planner's
// own free-space code (free_space.hpp). Where segment ab lies relative to a simple ring is decided
// with exact predicates and constructions (CGAL, exact kernel): the segment is cut at every point
// where it meets the ring, and each open piece between two such points lies wholly inside,
// outside or on the ring. A piece on the wrong side is forgiven only while every point of it is
// within `tolerance` [m] of the ring's edges (measured in double precision), so end points
// computed in floating point on an obstacle's edge do not count as entering it.
#pragma once

#include "coverage/polygon.hpp"

namespace aerie::coverage {

// @pre `ring` simple with at least 3 vertices, any orientation (for all three).

// Segment ab enters the interior of `ring` by more than `tolerance`.
bool segment_enters(const Point& a, const Point& b, const Ring& ring, double tolerance);

// Segment ab leaves the closed region bounded by `ring` by more than `tolerance`.
bool segment_leaves(const Point& a, const Point& b, const Ring& ring, double tolerance);

// p lies in the interior of `ring` (not on it), exactly.
bool strictly_inside(const Point& p, const Ring& ring);

}  // namespace aerie::coverage
