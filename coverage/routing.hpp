// The route stage of the planner: one agent's flight plan over its share, from above its start
// through lawnmower sweeps back to above its launch point, every transit a shortest free path
// (free_space.hpp), so no leg crosses an obstacle except the take-off and landing legs through
// the keep-out that holds the agent's own launch or start point.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "coverage/free_space.hpp"
#include "coverage/lanes.hpp"
#include "coverage/lawnmower.hpp"
#include "coverage/plan.hpp"

namespace aerie::coverage {

// Routes over its convex `regions`: neighbouring regions whose union is convex are merged first;
// then, nearest first, each region's lawnmower (best_sweeps(), in the variant whose first
// waypoint is nearest), taken from `sweeps`, which must be over `space` and params.kinematics.
AgentPlan route_regions(const AgentSpec& agent, std::vector<Ring> regions, const FreeSpace& space,
                        const PlanParams& params, SweepCache& sweeps);

// What the lanes of one grid share among agents need to route a share: the grid and pieces the
// lanes were placed on, lane_interval() of every whole lane and the `reach` [m] (the smallest
// half footprint length of all agents) they were computed for.
struct LaneRouting {
  const LaneGrid& grid;
  const std::vector<Ring>& pieces;
  const std::vector<std::optional<std::pair<double, double>>>& whole;
  double reach = 0;
};

// Routes the lanes of `share`: each lane's interval is split where it crosses a gap in what it
// must see (a keep-out across it) when that leaves at most kMaxOrderedParts parts, which are then
// flown in the order with the shortest transits (visit_order.hpp); more parts are flown
// boustrophedon from the end of the first or last lane, whichever variant has the shortest legs
// from the agent's start and back to its launch point.
AgentPlan route_lanes(const AgentSpec& agent, const LaneShare& share, const LaneRouting& lanes,
                      const FreeSpace& space, const PlanParams& params);

}  // namespace aerie::coverage
