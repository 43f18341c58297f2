// Where a MAV may fly: inside the arena's outer ring and outside every obstacle (the arena's holes
// and the keep-out zones). Answers point and segment queries and finds shortest transit paths that
// never cross an obstacle (visibility graph over the obstacle and boundary vertices, Dijkstra).
// Touching an obstacle's boundary is allowed; entering its interior is not.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "coverage/polygon.hpp"

namespace aerie::coverage {

class FreeSpace {
 public:
  // @param boundary counter-clockwise outer ring of the arena.
  // @param obstacles rings (any orientation) not to be entered.
  FreeSpace(Ring boundary, std::vector<Ring> obstacles);

  // Obstacles whose interior is allowed for one query, e.g. the keep-out around an agent's own
  // launch point for its take-off and landing legs.
  using Ignore = std::set<std::size_t>;

  // Index of the obstacle containing p (strictly inside), if any.
  std::optional<std::size_t> obstacle_at(const Point& p) const;

  // Inside the boundary (or on it) and not strictly inside an obstacle, within `tol` [m].
  bool contains(const Point& p, const Ignore& ignore = {}, double tol = 1e-6) const;

  // The whole closed segment ab is in free space (as `contains`).
  bool segment_free(const Point& a, const Point& b, const Ignore& ignore = {},
                    double tol = 1e-6) const;

  // The largest t in [0, 1] such that the segment from a to a + t (b - a) is in free space
  // (0 when a itself is not).
  double free_fraction(const Point& a, const Point& b, const Ignore& ignore = {},
                       double tol = 1e-6) const;

  // Shortest polyline from a to b through free space, both ends included; a straight segment
  // when that is free. Empty when no path exists (an end outside free space, or enclosed).
  // Each answer is kept: planning asks for the same transits again and again (not thread-safe).
  std::vector<Point> shortest_path(const Point& a, const Point& b, const Ignore& ignore = {}) const;

  const Ring& boundary() const { return boundary_; }
  const std::vector<Ring>& obstacles() const { return obstacles_; }

 private:
  struct Graph {
    std::vector<std::vector<std::pair<std::size_t, double>>> adjacency;
    std::vector<char> free;  // node i is in free space (`contains`)
  };
  const Graph& graph(const Ignore& ignore) const;
  std::vector<Point> search_path(const Point& a, const Point& b, const Ignore& ignore) const;
  bool strictly_inside(const Ring& ring, const Point& p, double tol) const;
  // segment_free(a, b, ignore, tol) for ends already known to be in free space.
  bool between_free(const Point& a, const Point& b, const Ignore& ignore, double tol) const;
  // Parameters along ab where it meets the boundary or an obstacle's edge; false when it crosses
  // one properly (then `cross` holds the smallest such parameter).
  bool meeting_params(const Point& a, const Point& b, const Ignore& ignore, double tol,
                      std::vector<double>& ts, double* cross) const;

  Ring boundary_;
  std::vector<Ring> obstacles_;
  std::vector<Box> boxes_;  // of the obstacles
  // Of each edge i (from vertex i to i + 1) of the boundary and of each obstacle: a segment
  // whose box does not meet an edge's box grown by the tolerance neither meets nor touches it.
  std::vector<Box> boundary_edge_boxes_;
  std::vector<std::vector<Box>> obstacle_edge_boxes_;
  std::vector<Point> nodes_;  // candidate corners of shortest paths
  mutable std::map<Ignore, Graph> graphs_;
  // shortest_path() answers by the bits of a and b, and the obstacles ignored.
  using PathKey = std::pair<std::array<std::uint64_t, 4>, Ignore>;
  mutable std::map<PathKey, std::vector<Point>> paths_;
};

}  // namespace aerie::coverage
