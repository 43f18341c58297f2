// Lawnmower (boustrophedon) path over one convex region, as in the paper: equally spaced sweeps
// whose spacing is the largest that does not exceed
//   d_max = (1 - overlap) * 2 * h * tan(fov / 2)
// i.e. the fewest sweeps that cover the region; the sweep direction is chosen among the region's
// edge directions (one of them gives the minimum width) to minimise flight time.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "coverage/flight_time.hpp"
#include "coverage/free_space.hpp"
#include "coverage/polygon.hpp"

namespace aerie::coverage {

// [m] the sweep spacing limit. @pre 0 < fov_rad < pi, 0 <= overlap < 1, altitude > 0.
double max_sweep_spacing(double altitude_m, double fov_rad, double overlap);

struct Sweeps {
  Point along;         // unit sweep direction
  int count = 0;       // number of sweeps
  double spacing = 0;  // [m] distance between neighbouring sweeps, <= d_max
  // Each sweep as (start, end) in the order of a left-to-right pass, all in the forward direction.
  std::vector<std::pair<Point, Point>> lines;
};

// Sweeps over `convex` in direction `along` (unit). Each sweep is responsible for the strip of
// width `spacing` around it. A sweep runs at least over its own chord of the region, and is
// extended where a slanted edge puts part of its strip more than `reach` [m] (half the camera
// footprint's along-track length) beyond the chord's ends; never into space where `space` forbids
// flying (the extension is cut back there). @pre convex counter-clockwise and convex; d_max > 0.
Sweeps sweeps_along(const Ring& convex, const Point& along, double d_max, const FreeSpace* space,
                    double reach = 0);

// The flying order of `sweeps`: boustrophedon, starting with the first or the last sweep and in
// its forward or backward direction (variant 0..3).
std::vector<Point> lawnmower_path(const Sweeps& sweeps, int variant);

// The sweep direction among the edge directions of `convex` that gives the shortest flight time
// for the path alone, and those sweeps.
Sweeps best_sweeps(const Ring& convex, double d_max, const FreeSpace* space, const Kinematics& k,
                   double reach = 0);

// best_sweeps() over one free space and kinematics, each result kept: planning asks for the same
// region at the same spacing again and again (every balancing round). A region is the same when
// its vertices are bit for bit. Not thread-safe; the space must outlive the cache.
class SweepCache {
 public:
  SweepCache(const FreeSpace* space, const Kinematics& k) : space_(space), k_(k) {}
  // best_sweeps(convex, d_max, space, k, reach); the reference stays valid while the cache lives.
  const Sweeps& best(const Ring& convex, double d_max, double reach = 0);

 private:
  const FreeSpace* space_;
  Kinematics k_;
  std::map<std::vector<std::uint64_t>, Sweeps> memo_;
};

}  // namespace aerie::coverage
