// Sweep lanes on one global grid over the whole area to cover, shared by all pieces and all MAVs,
// so that neighbouring pieces do not each round their own sweep count up, and a lane crossing
// several pieces is flown once. Lanes are paired (out and back), and the area is shared among
// MAVs by handing out whole pairs, cutting one pair across its length where a share ends: a MAV
// that owns an even number of lanes ends its sweeps at the end where it started.
//
//   LaneGrid grid = lane_grid(pieces, along, d_max);
//   auto shares = share_lanes(grid, pieces, fractions, launch, whole_lanes(pieces, grid, reach));
//   // shares[g].sections: the lanes of group g, shares[g].regions: its convex regions
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "coverage/free_space.hpp"
#include "coverage/polygon.hpp"

namespace aerie::coverage {

struct LaneGrid {
  Point along{1, 0};   // unit sweep direction
  Point across{0, 1};  // its left normal
  double v0 = 0;       // [m] offset across of the first lane's strip's low edge
  double spacing = 0;  // [m] distance between the strips' middles, <= d_max
  int count = 0;       // number of lanes
  // Set by place_lanes(): lane k flies shift[k] across from its strip's middle, and sees `swath`
  // [m] wide, so part of a strip beside a neighbour lane is that lane's to see (see
  // lane_interval()). `core[k]`: along-intervals of the part of the pieces only lane k sees.
  std::vector<double> shift;
  double swath = 0;
  std::vector<std::vector<std::pair<double, double>>> core;
  double lane(int k) const {
    return v0 + (k + 0.5) * spacing + (shift.empty() ? 0.0 : shift[static_cast<std::size_t>(k)]);
  }
  double edge(int k) const { return v0 + k * spacing; }  // low edge of strip k
};

// The fewest equally spaced lanes in direction `along` (unit) over `pieces`, spacing <= d_max.
LaneGrid lane_grid(const std::vector<Ring>& pieces, const Point& along, double d_max);

// Moves the lanes of `grid` across by up to (swath - spacing) / 2 each (so each still sees its
// whole strip), neighbours at most d_max apart, to shorten the lanes: a lane moved toward a
// neighbour strip's thin part beside an obstacle sees it, and that neighbour's lane need not
// fly along the obstacle. Lane positions are chosen by dynamic programming over three shifts
// each, minimising the total along-extent of what each lane alone sees.
void place_lanes(LaneGrid& grid, const std::vector<Ring>& pieces, double swath, double d_max);

// A part of lane k a group owns: along-offsets [lo, hi] (infinite for the whole lane).
struct LaneSection {
  int lane = 0;
  double lo = -1e300, hi = 1e300;
};

// The along-intervals between lane k's core intervals (empty before place_lanes()).
std::vector<std::pair<double, double>> lane_gaps(const LaneGrid& grid, int k);

// The along-interval [from, to] lane k must be flown over so that its strip's part of `pieces`
// with along-offset in [lo, hi] is seen: the strip's along-extent shortened by `reach` [m] (half
// the footprint's along-track length) at both ends. Empty when the strip is empty. After
// place_lanes(), the part of the strip a neighbour lane sees (inside its footprint, along its
// core intervals) is left out.
std::optional<std::pair<double, double>> lane_interval(const std::vector<Ring>& pieces,
                                                       const LaneGrid& grid,
                                                       const LaneSection& section, double reach);

struct LaneShare {
  std::vector<LaneSection> sections;  // in lane order
  std::vector<Ring> regions;          // convex, the parts of `pieces` the sections own
};

// Shares the lanes among groups holding `fractions` (summing to 1) of the lanes' flying length:
// whole pairs of neighbouring lanes, and where a share ends inside a pair both of its lanes are
// cut at the same along-offset. The part of a cut pair nearer `launch` (along the lanes) goes to
// the group whose lanes lie farther across from `launch`: it flies out and back on its own
// lanes, and the other group goes on to the far end. Groups are in lane order.
// lane_interval() of every whole lane k of `grid`, at index k.
std::vector<std::optional<std::pair<double, double>>> whole_lanes(const std::vector<Ring>& pieces,
                                                                  const LaneGrid& grid,
                                                                  double reach);

// `whole` is whole_lanes(pieces, grid, reach).
std::vector<LaneShare> share_lanes(
    const LaneGrid& grid, const std::vector<Ring>& pieces, const std::vector<double>& fractions,
    const Point& launch, const std::vector<std::optional<std::pair<double, double>>>& whole);

// The waypoints flying lane segment from `a` to `b` in `space`: the free parts of the segment,
// an end inside an obstacle (or outside the boundary) moved to the nearest free point when that
// is within `max_shift` [m]. Consecutive waypoints need a transit where the segment is blocked.
std::vector<Point> lane_waypoints(const Point& a, const Point& b, const FreeSpace& space,
                                  double max_shift);

}  // namespace aerie::coverage
