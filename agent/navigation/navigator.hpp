// Waypoint navigator: turns "take off / fly this path / go there / hold / land" into a
// time-parametrised reference for the controller. Each straight segment is flown rest to rest
// with the velocity ramp of MBZIRC.md (accelerate at `acceleration` to `speed`, cruise, brake),
// so a segment of length d takes t = d < 2 d_acc ? 2 sqrt(d/a) : 2 t_acc + (d - 2 d_acc)/v.
// A segment starts only when the previous one's end was reached (arrival detection on the
// estimate), so a MAV held back (wind, collision avoidance) is waited for, never left behind.
// It remembers the waypoint being flown to, so an interrupted path resumes there.
//
// Pure logic with no executor, bus or HAL: the agent calls update() from its control timer and
// horizon()/setpoint() for the references. Deterministic.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "agent/navigation/setpoint.hpp"
#include "protocol/time.hpp"

namespace aerie::navigation {

struct NavigatorConfig {
  double speed = 2.0;              // [m/s] default cruise speed (a waypoint may ask for less)
  double acceleration = 4.0;       // [m/s^2] ramp limit
  double climb_speed = 1.0;        // [m/s] take-off
  double descent_speed = 0.5;      // [m/s] landing, last metres
  double arrival_radius = 0.3;     // [m] reached when this close ...
  double arrival_speed = 0.3;      // [m/s] ... and slower than this (final waypoint, hold)
  double pass_radius = 0.5;        // [m] intermediate waypoints: close enough to go on
  double touchdown_height = 0.15;  // [m] above the landing point: landed when below and slow
};

enum class Phase { kIdle, kTakeoff, kPath, kGoTo, kHold, kLand, kLanded };

struct PathWaypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu]
  double yaw = 0;    // [rad] heading to hold on the segment towards it; NaN: keep the current
  double speed = 0;  // [m/s] cruise limit on the segment towards it; 0: the config's speed
};

class Navigator {
 public:
  explicit Navigator(NavigatorConfig config = {});

  // Each command starts from `from` (the current estimate's position) at time `now` and replaces
  // whatever was being flown. @throws std::invalid_argument on non-finite input.
  void takeoff(Time now, const Eigen::Vector3d& from, double altitude_m, double yaw);
  // Flies path[start] .. path.back(); path may be empty (done at once).
  // @throws std::invalid_argument when start > path.size().
  void fly_path(Time now, const Eigen::Vector3d& from, std::vector<PathWaypoint> path,
                std::size_t start = 0);
  // Continues the last path from the remembered waypoint (after hold/go_to); no-op if none.
  void resume(Time now, const Eigen::Vector3d& from);
  void go_to(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  void hold(Time now, const Eigen::Vector3d& at);
  // Flies level to above `at` (if not there), then descends onto it.
  void land(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& at);

  // Arrival detection and segment switching; call at the control rate with the estimate.
  void update(Time now, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);

  // The reference at time t (t may lie in the future: what the plan says then, assuming
  // arrivals on time), and n samples every `step` from `now` for a predictive controller.
  Setpoint setpoint(Time t) const;
  std::vector<Setpoint> horizon(Time now, Duration step, int n) const;

  Phase phase() const;
  // The current command is complete: take-off altitude reached, path flown, go-to target
  // reached, landed. Hold is never done.
  bool done() const;
  // Index (into the path given to fly_path) of the waypoint being flown to; path size when the
  // path is complete.
  std::size_t waypoint_index() const;
  std::size_t waypoint_count() const;

 private:
  struct Impl;
  // (implementation-defined)
};

}  // namespace aerie::navigation
