// Multi-MAV coverage planner, a pipeline of four stages (coverage/README.md):
//   decompose  the area to cover into convex pieces (decomposition.hpp), the cheapest of
//              several decompositions of each component;
//   share      the pieces among N MAVs by each sharing strategy (strategies.hpp), the fractions
//              corrected by measured flight times until balanced (balancing.hpp);
//   route      each MAV's share into one path from above its start through lawnmower sweeps back
//              to above its launch point, whose transits never cross an obstacle (routing.hpp);
//   check      a plan against the area and the obstacles in exact geometry (validate_plan).
// The strategy whose balanced plan has the shortest makespan wins.
//
//   Arena arena = load_arena_geojson("arena.geojson");
//   Plan plan = plan_coverage(arena, default_agents(arena, 3, params), params);
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "coverage/arena.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/flight_time.hpp"
#include "coverage/free_area.hpp"
#include "coverage/free_space.hpp"
#include "coverage/plan.hpp"
#include "coverage/polygon.hpp"
#include "protocol/constants.hpp"

namespace aerie::coverage {

// The most agents a plan is made for.
inline constexpr int kMaxAgents = 64;
// [m] the largest east or north extent of an arena's outer ring the planner takes (planning time
// grows with the number of sweeps: a 20 km arena would plan for minutes).
inline constexpr double kMaxArenaExtent = aerie::kMaxArenaExtent;
// [m] how far outside the arena's bounding box an agent's launch point or start may lie.
inline constexpr double kMaxAgentOffset = 2'000;

// Checks the parameters. @throws PlanError naming the bad one.
void check_params(const PlanParams& params, int agents);

// Checks that `arena` is one the planner takes: every coordinate finite, its outer ring at most
// kMaxArenaExtent across in east and in north, at most kMaxArenaVertices vertices.
// @throws PlanError saying which bound is exceeded and by how much.
void check_arena(const Arena& arena);

// Checks the agents against the arena `bounds` [m] [enu] (min, max corner of the area flown):
// ids 1..999 and unique, altitudes finite and positive, launch points and starts finite and within
// kMaxAgentOffset of the bounds. @throws PlanError naming the agent and the bad value.
void check_agents(const std::vector<AgentSpec>& agents, const Point& bounds_min,
                  const Point& bounds_max);

// N agents with ids 1..N, altitudes altitude_m + i * altitude_step_m (or `altitudes` when given:
// one value for all, or one per agent), launch points from the arena (or a shared default at
// the arena's south-west corner). @throws PlanError for N outside 1..kMaxAgents or a bad altitude
// list.
std::vector<AgentSpec> default_agents(const Arena& arena, int n, const PlanParams& params,
                                      const std::vector<double>& altitudes = {});

// Where MAVs may fly over `arena`: inside its outer ring, outside its holes and keep-outs.
FreeSpace flyable_space(const Arena& arena);

// Plans the whole free area of `arena`. @throws PlanError for bad input (check_params,
// check_arena, check_agents).
Plan plan_coverage(const Arena& arena, const std::vector<AgentSpec>& agents,
                   const PlanParams& params);

// Plans `to_cover` (e.g. what is left after a MAV was lost) among `agents` (those alive, with
// `start` set to where they are), flying in `space`. @throws PlanError for bad parameters or
// agents (check_params, check_agents against the bounding box of `space`).
Plan plan_area(const FreeArea& to_cover, const FreeSpace& space,
               const std::vector<AgentSpec>& agents, const PlanParams& params);

// Re-allocation: the free area minus the swaths already flown, among the agents still alive.
// @throws PlanError as plan_coverage, and for a swath with a non-finite end.
Plan replan_remaining(const Arena& arena, const std::vector<Swath>& flown,
                      const std::vector<AgentSpec>& alive, const PlanParams& params);

// The swaths of a plan's paths (every segment, with its agent's footprint width); of agent `id`
// only its first `upto_waypoint` waypoints when given.
std::vector<Swath> plan_swaths(const Plan& plan);
std::vector<Swath> agent_swaths(const AgentPlan& agent, std::size_t upto_waypoint);

// Problems with a plan, empty when valid: regions convex and pairwise disjoint, their areas
// summing to the area to cover (relative error below 1e-9), no path segment leaving the arena or
// through an obstacle of `space` by more than 1e-6 m, tested in exact geometry
// (segment_check.hpp), not with the free-space code the planner routes by. An agent's first leg
// may cross the obstacle that holds its start, its last the one that holds its launch point.
std::vector<std::string> validate_plan(const Plan& plan, const FreeSpace& space);

}  // namespace aerie::coverage
