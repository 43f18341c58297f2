#include "coverage/routing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coverage/decomposition.hpp"
#include "coverage/lawnmower.hpp"
#include "coverage/visit_order.hpp"

namespace aerie::coverage {
namespace {

// Appends a free path from the path's last point to `to` (the first point included only when
// the path is empty).
void go_to(std::vector<Point>& path, const Point& to, const FreeSpace& space,
           const FreeSpace::Ignore& ignore = {}) {
  if (path.empty()) {
    path.push_back(to);
    return;
  }
  if ((path.back() - to).norm() < 1e-9) return;
  std::vector<Point> leg = space.shortest_path(path.back(), to, ignore);
  if (leg.size() < 2) leg = {path.back(), to};  // no free path: validate_plan reports it
  path.insert(path.end(), leg.begin() + 1, leg.end());
}

// An agent's plan with its camera figures and nothing flown yet.
AgentPlan start_plan(const AgentSpec& agent, const PlanParams& params) {
  AgentPlan out;
  out.id = agent.id;
  out.altitude_m = agent.altitude_m;
  out.swath_m = footprint_width(agent.altitude_m, params);
  out.footprint_length_m = params.aspect * out.swath_m;
  out.spacing_m = sweep_spacing(agent.altitude_m, params);
  out.launch = agent.launch;
  return out;
}

// Closes `path` at the agent's launch point and fills in the plan's figures; path[first_sweep ..
// last_sweep] is the sweep part.
void finish(AgentPlan& out, const AgentSpec& agent, std::vector<Point> path,
            std::vector<Ring> regions, std::size_t first_sweep, std::size_t last_sweep,
            const FreeSpace& space, const Kinematics& k) {
  FreeSpace::Ignore launch_zone;
  if (auto o = space.obstacle_at(agent.launch)) launch_zone.insert(*o);
  go_to(path, agent.launch, space, launch_zone);
  // A waypoint in the middle of a straight stretch is dropped: the MAV need not stop there.
  std::vector<Point> kept;
  std::size_t first = first_sweep, last = last_sweep;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i != first_sweep && i != last_sweep && !kept.empty() && i + 1 < path.size() &&
        distance_to_segment(path[i], kept.back(), path[i + 1]) < 1e-6 &&
        (path[i] - kept.back()).dot(path[i + 1] - path[i]) > 0) {
      continue;
    }
    if (i == first_sweep) first = kept.size();
    if (i == last_sweep) last = kept.size();
    kept.push_back(path[i]);
  }
  first_sweep = first;
  last_sweep = last;
  out.path = std::move(kept);
  out.area_m2 = 0;
  for (const Ring& r : regions) out.area_m2 += std::abs(signed_area(r));
  out.regions = std::move(regions);
  out.length_m = path_length(out.path);
  if (first_sweep <= last_sweep) {
    const std::vector<Point> sweep(out.path.begin() + static_cast<std::ptrdiff_t>(first_sweep),
                                   out.path.begin() + static_cast<std::ptrdiff_t>(last_sweep) + 1);
    out.sweep_length_m = path_length(sweep);
    out.sweep_time_s = path_time(sweep, k);
  }
  const double climb = agent.start ? 0 : segment_time(agent.altitude_m, k);
  out.time_s = climb + path_time(out.path, k) + segment_time(agent.altitude_m, k);
}

}  // namespace

AgentPlan route_regions(const AgentSpec& agent, std::vector<Ring> regions, const FreeSpace& space,
                        const PlanParams& params, SweepCache& cache) {
  AgentPlan out = start_plan(agent, params);
  const double reach = out.footprint_length_m / 2;
  const Kinematics& k = params.kinematics;

  // Merge the agent's own neighbouring pieces where their union is convex: one lawnmower over
  // the union has no more sweeps and fewer transits.
  regions =
      merge_convex(std::move(regions), [](const Ring&, const Ring&, const Ring&) { return true; });

  const Point start = agent.start.value_or(agent.launch);
  FreeSpace::Ignore start_zone;
  if (auto o = space.obstacle_at(start)) start_zone.insert(*o);

  std::vector<Point> path{start};
  std::size_t first_sweep = SIZE_MAX, last_sweep = 0;
  std::vector<char> done(regions.size(), 0);
  std::vector<Sweeps> sweeps;
  for (const Ring& r : regions) sweeps.push_back(cache.best(r, out.spacing_m, reach));
  for (std::size_t n = 0; n < regions.size(); ++n) {
    // Next: the region and variant whose first waypoint is nearest.
    std::size_t bi = 0;
    int bv = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < regions.size(); ++i) {
      if (done[i] || sweeps[i].lines.empty()) continue;
      for (int v = 0; v < 4; ++v) {
        const std::vector<Point> lp = lawnmower_path(sweeps[i], v);
        const double d = (lp.front() - path.back()).norm();
        if (d < bd) {
          bd = d;
          bi = i;
          bv = v;
        }
      }
    }
    if (!std::isfinite(bd)) break;
    done[bi] = 1;
    const std::vector<Point> lp = lawnmower_path(sweeps[bi], bv);
    go_to(path, lp.front(), space, path.size() == 1 ? start_zone : FreeSpace::Ignore{});
    first_sweep = std::min(first_sweep, path.size() - 1);
    for (std::size_t i = 1; i < lp.size(); ++i) {
      // Inside the convex region a straight leg is free; elsewhere (sweep extensions) check.
      if (in_ring(regions[bi], path.back(), 1e-6) && in_ring(regions[bi], lp[i], 1e-6)) {
        path.push_back(lp[i]);
      } else {
        go_to(path, lp[i], space);
      }
    }
    last_sweep = path.size() - 1;
    out.sweeps += sweeps[bi].count;
  }
  finish(out, agent, std::move(path), std::move(regions), first_sweep, last_sweep, space, k);
  return out;
}

AgentPlan route_lanes(const AgentSpec& agent, const LaneShare& share, const LaneRouting& lanes,
                      const FreeSpace& space, const PlanParams& params) {
  const LaneGrid& grid = lanes.grid;
  const double reach = lanes.reach;
  AgentPlan out = start_plan(agent, params);
  std::vector<std::pair<Point, Point>> rows;
  // The same rows split where the lane crosses a gap in what it must see (a keep-out across
  // it), the lane of each part.
  std::vector<std::pair<Point, Point>> parts;
  const bool few = share.sections.size() <= kMaxOrderedParts;
  for (const LaneSection& s : share.sections) {
    const bool all = s.lo <= -1e299 && s.hi >= 1e299;
    if (auto iv = all ? lanes.whole[static_cast<std::size_t>(s.lane)]
                      : lane_interval(lanes.pieces, grid, s, reach)) {
      const Point c = grid.across * grid.lane(s.lane);
      rows.emplace_back(c + grid.along * iv->first, c + grid.along * iv->second);
      double from = iv->first;
      if (few && !grid.core.empty()) {
        for (const auto& gap : lane_gaps(grid, s.lane)) {
          const double g_lo = std::max(gap.first, s.lo), g_hi = std::min(gap.second, s.hi);
          if (g_hi - g_lo <= 2 * reach || g_lo - reach <= from || g_hi + reach >= iv->second)
            continue;
          if (lane_interval(lanes.pieces, grid, LaneSection{s.lane, g_lo, g_hi}, reach)) continue;
          parts.emplace_back(c + grid.along * from, c + grid.along * (g_lo - reach));
          from = g_hi + reach;
        }
      }
      parts.emplace_back(c + grid.along * from, c + grid.along * iv->second);
    }
  }
  const Point start = agent.start.value_or(agent.launch);
  std::vector<Point> order;
  if (!parts.empty() && parts.size() <= kMaxOrderedParts) {
    // Few parts: the order and directions with the shortest straight transits.
    for (const auto& [from, to] : visit_order(parts, start, agent.launch)) {
      order.push_back(from);
      order.push_back(to);
    }
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (int v = 0; v < 4 && !rows.empty(); ++v) {
      Sweeps sw;
      sw.lines = rows;
      const std::vector<Point> lp = lawnmower_path(sw, v);
      const double d = (lp.front() - start).norm() + (lp.back() - agent.launch).norm();
      if (d < best - 1e-9) {
        best = d;
        order = lp;
      }
    }
  }
  FreeSpace::Ignore start_zone;
  if (auto o = space.obstacle_at(start)) start_zone.insert(*o);
  std::vector<Point> path{start};
  std::size_t first_sweep = SIZE_MAX, last_sweep = 0;
  for (std::size_t i = 0; i + 1 < order.size(); i += 2) {
    for (const Point& w : lane_waypoints(order[i], order[i + 1], space, grid.spacing / 2)) {
      go_to(path, w, space, path.size() == 1 ? start_zone : FreeSpace::Ignore{});
      first_sweep = std::min(first_sweep, path.size() - 1);
    }
    last_sweep = path.size() - 1;
  }
  out.sweeps = static_cast<int>(rows.size());
  finish(out, agent, std::move(path), share.regions, first_sweep, last_sweep, space,
         params.kinematics);
  return out;
}

}  // namespace aerie::coverage
