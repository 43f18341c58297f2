// Multi-MAV coverage planner: the area to cover is split into convex regions, the regions are
// shared among N MAVs so that their flight times are balanced (regions are cut along their sweep
// direction where a share ends inside one), and each MAV gets one lawnmower path over its
// regions, from above its launch point back to it, whose transits never cross an obstacle.
//
//   Arena arena = load_arena_geojson("arena.geojson");
//   Plan plan = plan_coverage(arena, default_agents(arena, 3, params), params);
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "coverage/arena.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/flight_time.hpp"
#include "coverage/free_area.hpp"
#include "coverage/free_space.hpp"
#include "coverage/polygon.hpp"

namespace aerie::coverage {

struct PlanParams {
  double fov_deg = 90;  // [deg] camera lateral field of view, in (0, 180)
  // [-] footprint length along track over its width across track, in (0, 1]: 0.75 for a 4:3
  // sensor with its long side across track (the paper's 2048 x 1536 camera)
  double aspect = 0.75;
  double overlap = 0.2;        // [-] view overlap between neighbouring sweeps, in [0, 1)
  Kinematics kinematics;       // speed and acceleration limits
  double altitude_m = 5;       // [m] altitude of the first agent when an agent gives none
  double altitude_step_m = 1;  // [m] added per agent, so agents fly at distinct altitudes
};

struct AgentSpec {
  int id = 1;                  // agent id, 1..999
  double altitude_m = 5;       // [m] above the enu origin, > 0
  Point launch{0, 0};          // [m] [enu] take-off and landing point
  std::optional<Point> start;  // [m] [enu] where it is now, if already flying (re-planning)
};

struct AgentPlan {
  int id = 0;
  double altitude_m = 0;
  double swath_m = 0;             // [m] camera footprint width 2 h tan(fov/2)
  double footprint_length_m = 0;  // [m] along-track footprint length, aspect * swath_m
  double spacing_m = 0;           // [m] sweep spacing limit d_max
  Point launch{0, 0};
  std::vector<Ring> regions;  // its share, convex, counter-clockwise
  std::vector<Point> path;    // [m] [enu] at altitude_m, from above its start to above launch
  int sweeps = 0;
  double area_m2 = 0;
  double length_m = 0;        // [m] the whole path, take-off and landing legs included
  double time_s = 0;          // [s] take-off + path + landing, velocity-ramp model
  double sweep_length_m = 0;  // [m] from the first sweep's start to the last sweep's end
  double sweep_time_s = 0;    // [s] the same part of the path
};

struct Plan {
  FreeArea area;  // what was to be covered
  std::vector<AgentPlan> agents;
  double makespan_s = 0;  // [s] largest agent time
  double imbalance = 0;   // [-] makespan / mean agent time
  double total_length_m = 0;
  double sweep_makespan_s = 0;      // [s] largest sweep_time_s
  double total_sweep_length_m = 0;  // [m] sum of sweep_length_m
  double planning_ms = 0;           // [ms] wall time of planning (not of coverage measurement)
  std::string decomposition;        // decomposition method(s) used
  std::string strategy;             // how the area was shared
  std::vector<std::string> warnings;
};

// Checks the parameters. @throws PlanError naming the bad one.
void check_params(const PlanParams& params, int agents);

// N agents with ids 1..N, altitudes altitude_m + i * altitude_step_m (or `altitudes` when given:
// one value for all, or one per agent), launch points from the arena (or a shared default at
// the arena's south-west corner). @throws PlanError for N outside 1..16 or a bad altitude list.
std::vector<AgentSpec> default_agents(const Arena& arena, int n, const PlanParams& params,
                                      const std::vector<double>& altitudes = {});

// Where MAVs may fly over `arena`: inside its outer ring, outside its holes and keep-outs.
FreeSpace flyable_space(const Arena& arena);

// Plans the whole free area of `arena`. @throws PlanError for bad input.
Plan plan_coverage(const Arena& arena, const std::vector<AgentSpec>& agents,
                   const PlanParams& params);

// Plans `to_cover` (e.g. what is left after a MAV was lost) among `agents` (those alive, with
// `start` set to where they are), flying in `space`.
Plan plan_area(const FreeArea& to_cover, const FreeSpace& space,
               const std::vector<AgentSpec>& agents, const PlanParams& params);

// Re-allocation: the free area minus the swaths already flown, among the agents still alive.
Plan replan_remaining(const Arena& arena, const std::vector<Swath>& flown,
                      const std::vector<AgentSpec>& alive, const PlanParams& params);

// The swaths of a plan's paths (every segment, with its agent's footprint width); of agent `id`
// only its first `upto_waypoint` waypoints when given.
std::vector<Swath> plan_swaths(const Plan& plan);
std::vector<Swath> agent_swaths(const AgentPlan& agent, std::size_t upto_waypoint);

// Problems with a plan, empty when valid: regions convex and pairwise disjoint, their areas
// summing to the area to cover (relative error below 1e-9), no path segment through an obstacle
// (an agent's take-off and landing legs may cross the keep-out that holds its launch point).
std::vector<std::string> validate_plan(const Plan& plan, const FreeSpace& space);

}  // namespace aerie::coverage
