// The order in which one MAV flies a few straight parts (lane segments, each in either
// direction), found exactly: Held-Karp dynamic programming over (parts flown, last part, its
// direction), O(2^m m^2) for m parts. It minimises the straight transit distances from `start`
// to the first part, between parts, and from the last part to `end`; the parts' own lengths are
// the same in every order.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "coverage/polygon.hpp"

namespace aerie::coverage {

// The most parts visit_order() accepts: 8 parts take 2^8 * 8 * 2 states, a few thousand.
inline constexpr std::size_t kMaxOrderedParts = 8;

// A straight part as (first, second) end point; flown first -> second or second -> first.
using Part = std::pair<Point, Point>;

// The parts in flying order, each as (where it is entered, where it is left). Among orders of
// equal length (within 1e-9 m) the first found wins, so the result is deterministic.
// Empty for no parts. @throws std::invalid_argument for more than kMaxOrderedParts parts.
std::vector<Part> visit_order(const std::vector<Part>& parts, const Point& start, const Point& end);

}  // namespace aerie::coverage
