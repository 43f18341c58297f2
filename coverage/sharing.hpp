// Sharing the convex pieces of an area among agents: a visiting order, and two ways to cut the
// pieces into one group per agent holding given fractions of the area. Cuts run along a
// direction, so every part stays convex.
#pragma once

#include <functional>
#include <vector>

#include "coverage/polygon.hpp"

namespace aerie::coverage {

// A convex piece of the area to cover.
struct Piece {
  Ring ring;
  double area;
  Point center;
};

Piece make_piece(Ring ring);

// Visiting order of the pieces: nearest neighbour from `start`, then 2-opt on centre distances.
std::vector<std::size_t> visiting_order(const std::vector<Piece>& pieces, const Point& start);

// Cuts the ordered pieces into consecutive groups holding `fractions` (summing to 1) of the area;
// the piece where a share ends is cut along direction_of(piece), the part nearer the group's
// previous piece (or group_starts[g] for its first) going to the group.
std::vector<std::vector<Ring>> share_in_order(
    const std::vector<Piece>& ordered, const std::vector<double>& fractions,
    const std::vector<Point>& group_starts, const std::function<Point(const Ring&)>& direction_of);

// Cuts every piece with lines parallel to `along` (unit) into consecutive bands holding
// `fractions` of the area, ordered by their offset across `along`.
std::vector<std::vector<Ring>> share_in_bands(const std::vector<Piece>& pieces, const Point& along,
                                              const std::vector<double>& fractions);

}  // namespace aerie::coverage
