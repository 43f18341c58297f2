// Convex decomposition of a polygon with holes. Several decompositions are computed and each
// result is validated (every piece convex and simple, pieces pairwise disjoint, areas summing to
// the polygon's): CGAL 5.5's optimal partition rejects holes, can return an invalid piece and
// breaks on collinear vertices, and Release builds do not check its postconditions. Among the
// valid ones the cheapest under `cost` wins. Adjacent pieces whose union is convex are merged.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "coverage/polygon.hpp"

namespace aerie::coverage {

// [m] how far a vertex of a "convex" piece may lie on the wrong side of its neighbours' chord:
// arenas given in WGS84 come back to enu with sub-millimetre noise.
inline constexpr double kConvexTolerance = 1e-4;

using DecompositionCost = std::function<double(const std::vector<Ring>&)>;

struct Decomposition {
  std::vector<Ring> pieces;           // counter-clockwise, convex
  std::string method;                 // which algorithm produced it
  std::vector<std::string> rejected;  // candidates that failed validation, with the reason
};

// @pre region.outer counter-clockwise, holes clockwise, the whole a valid polygon with holes.
// @throws std::runtime_error when no candidate is valid (not seen on any input so far).
Decomposition convex_decomposition(const PolygonWithHoles& region, const DecompositionCost& cost);

// Empty when `pieces` is a valid convex decomposition of `region`; otherwise why not.
std::string validate_decomposition(const PolygonWithHoles& region, const std::vector<Ring>& pieces);

// Greedily merges pairs of pieces whose union is convex (largest merged area first) while
// `accept(a, b, merged)` agrees. The merged piece is the exact union, so areas are kept.
std::vector<Ring> merge_convex(
    std::vector<Ring> pieces,
    const std::function<bool(const Ring&, const Ring&, const Ring&)>& accept);

}  // namespace aerie::coverage
