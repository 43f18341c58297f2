// The coverage planner's value types: what it is asked (parameters, agents) and what it answers
// (one flight plan per agent and the figures of the whole), shared by every stage of the pipeline
// in planner.hpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "coverage/flight_time.hpp"
#include "coverage/free_area.hpp"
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

// [m] camera footprint width across track at `altitude_m`: 2 h tan(fov / 2).
double footprint_width(double altitude_m, const PlanParams& params);

// [m] the sweep spacing limit d_max at `altitude_m` (lawnmower.hpp).
double sweep_spacing(double altitude_m, const PlanParams& params);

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

// Fills in the plan's figures (makespan, imbalance, totals) from its agents' plans.
void summarize(Plan& plan);

}  // namespace aerie::coverage
