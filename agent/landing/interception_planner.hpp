// The Challenge 1 interception planner (paper "Trajectory Planning"): minimum-jerk motion
// primitives (motion_primitive.hpp) in a graph over the platform's predicted 4-D trajectory,
// searched with Dijkstra, replanned from the current state at every call (the agent calls it at
// the camera's 50 Hz).
//
// The graph. Node 0 is the MAV's current state. Nodes 1..N are targets at times
// t_k = k node_step_s (k = 1..N, t_N <= horizon): the state the MAV should have at t_k in the
// current mode. Edges: 0 -> k, the primitive from now to target k in t_k (an interception),
// kept only when input and state feasible (final approach: never descending faster than
// max_descent_speed_mps); k -> k+1, the primitive between consecutive targets
// (riding along once intercepted), input-checked (an infeasible one costs `infeasible_cost`).
// Edge cost: integral of |jerk|^2 over the edge, plus time_weight t_k on the interception
// edge (the time until the MAV is where it should be). The plan is the cheapest path from node 0
// to node N: which target to intercept, and when.
//
// The targets by mode (enu; the platform's position, velocity and acceleration at t_k from the
// prediction by finite differences, the first from the current estimate):
//   kSearch         hover search_altitude_m over the request's search point, at rest;
//   kFollow         follow_height_m above the deck, the deck's velocity and acceleration;
//   kFinalApproach  over the deck (relative position and velocity zero horizontally), the
//                   height above the deck falling from the MAV's present one, its speed
//                   going from the MAV's present vertical speed (clamped to
//                   [-descent_speed_mps, 0]) to descent_speed_mps exponentially with time
//                   constant descent_ramp_s, on through the deck plane (contact ends the descent; a
//                   floor would be a kink the graph avoids by intercepting late).
// Without a feasible interception the plan is the gentlest interception (the longest,
// `feasible` false): the caller flies it and replans 20 ms later.
//
// Pure computation, no state between calls: deterministic, thread-compatible.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "agent/landing/motion_primitive.hpp"
#include "agent/landing/platform_filter.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::landing {

AERIE_ENUM(PlannerMode, std::int8_t, kSearch, kFollow, kFinalApproach);

struct PlannerConfig {
  double search_altitude_m = 8;         // [m] [enu z] search hover over the search point
  double follow_height_m = 2.0;         // [m] above the deck
  double descent_speed_mps = 0.7;       // [m/s] final approach, < max_descent_speed_mps
  double max_descent_speed_mps = 0.75;  // [m/s] the paper's descent limit
  double descent_ramp_s = 0.5;          // [s] time constant of the descent's start
  double node_step_s = 0.2;             // [s] targets every step ...
  double horizon_s = 8.0;               // [s] ... up to this far ahead (follow, final approach)
  double search_horizon_s = 16.0;       // [s] (search: the hover point is farther)
  double time_weight = 100;             // [m^2/s^6] cost per second until interception
  double infeasible_cost = 1e6;         // [m^2/s^5] of an infeasible ride-along edge
  double speed_max_mps = 8.0;           // [m/s] state limit of every primitive
  double clearance_m = 1.0;             // [m] search and follow primitives stay this above the deck
  InputLimits input;
};

// What a plan is asked for. The platform's trajectory is PlatformFilter::predict_trajectory()'s
// (t > 0 after now, ascending, evenly spaced; positions at deck height).
struct PlanRequest {
  PlannerMode mode = PlannerMode::kSearch;
  KinematicState mav;                                           // [enu] now
  Eigen::Vector2d search_xy = Eigen::Vector2d::Zero();          // [m] [enu] search hover point
  double deck_z_m = 1.5;                                        // [m] [enu z]
  Eigen::Vector2d platform_position = Eigen::Vector2d::Zero();  // [m] [enu] now
  Eigen::Vector2d platform_velocity = Eigen::Vector2d::Zero();  // [m/s] [enu] now
  std::span<const PredictedPoint> platform;                     // the prediction (not search)
};

struct Plan {
  bool feasible = false;                  // the interception edge passed every check
  double cost = 0;                        // of the path through the graph
  double intercept_s = 0;                 // [s] after now: when the MAV is at its target
  int edges_evaluated = 0;                // primitives built and checked
  std::vector<MotionPrimitive> segments;  // consecutive, the first starting now

  double duration() const;
  // The planned state t [s] after now; beyond the last segment its end state moved on at its
  // end velocity (no acceleration). @pre !segments.empty().
  KinematicState at(double t) const;
};

class InterceptionPlanner {
 public:
  // @throws std::invalid_argument for a non-positive step or horizon, a descent speed outside
  // (0, max_descent_speed_mps], or a negative height or weight.
  explicit InterceptionPlanner(PlannerConfig config = {});

  const PlannerConfig& config() const { return config_; }

  // The targets of a request (nodes 1..N): times [s] and states, as the graph uses them.
  // Follow and final approach take every round(node_step_s / prediction step)-th predicted point
  // up to horizon_s that has a point after it (central differences). @throws std::invalid_argument
  // when follow or final approach get fewer than two predicted points, non-ascending times, or
  // no point within the horizon that has one after it.
  std::vector<std::pair<double, KinematicState>> targets(const PlanRequest& request) const;

  // The cheapest path through the graph. @throws as targets(), and for a non-finite state.
  Plan plan(const PlanRequest& request) const;

 private:
  PlannerConfig config_;
};

}  // namespace aerie::landing
