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
#include "protocol/ramp_profile.hpp"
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

// Yaw: each leg holds one heading (a step at the leg's start, no yaw ramp); NaN means "keep the
// reference's current heading". Before the first command the reference is all zero (kIdle).
class Navigator {
 public:
  // @throws std::invalid_argument unless every config value is finite and > 0.
  explicit Navigator(NavigatorConfig config = {});

  // Each command starts from `from` (the current estimate's position) at time `now` and replaces
  // whatever was being flown. @throws std::invalid_argument on non-finite input.

  // Vertical climb (ramp at climb_speed) from `from` to enu z = altitude_m (absolute, not above
  // `from`); done when the estimate is within arrival_radius of the top and slower than
  // arrival_speed. yaw [rad], NaN: keep. `climb_speed` [m/s] instead of the config's when
  // given (@throws std::invalid_argument unless finite and > 0).
  void takeoff(Time now, const Eigen::Vector3d& from, double altitude_m, double yaw,
               std::optional<double> climb_speed = std::nullopt);
  // Flies path[start] .. path.back(); path may be empty (done at once, holding at `from`).
  // Legs: from -> path[start] -> ... each rest to rest; an intermediate waypoint is reached
  // within pass_radius, the last one as takeoff's top. A waypoint speed above config.speed is
  // capped to it. The path is remembered for resume() until the next fly_path.
  // @throws std::invalid_argument when start > path.size(), a position is not finite, a yaw is
  // infinite or a speed is negative or not finite.
  void fly_path(Time now, const Eigen::Vector3d& from, std::vector<PathWaypoint> path,
                std::size_t start = 0);
  // Continues the last path from the remembered waypoint (after hold/go_to): a leg from `from`
  // to path[waypoint_index()], then the rest. No-op if fly_path was never called; a completed
  // path gives a completed (done) path command holding at `from`.
  void resume(Time now, const Eigen::Vector3d& from);
  // One leg at config.speed, arrival as takeoff's top; yaw kept.
  void go_to(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  // The reference stays at `at` (zero velocity, yaw kept); never done.
  void hold(Time now, const Eigen::Vector3d& at);
  // Flies level (at from.z) to above `at` if farther than arrival_radius from there (and stops
  // there, as takeoff's top), then descends (ramp at descent_speed) onto `at`. Landed (phase
  // kLanded, done) when, during the descent, the estimate is less than touchdown_height above
  // at.z and slower than arrival_speed; the reference then stays at `at`.
  void land(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& at);

  // Arrival detection and segment switching; call at the control rate with the estimate
  // ([m], [m/s], enu). The next leg starts when the current one's reference has ended and the
  // estimate has arrived, whichever is later (on time: exactly at the reference's end, so the
  // flight time is the sum of the ramp times). A call with `now` before the latest command or
  // update is ignored. @throws std::invalid_argument on non-finite position or velocity.
  void update(Time now, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);

  // The reference at time t (t may lie in the future: what the plan says then, assuming
  // arrivals on time, i.e. a late leg end at the latest update time), and n samples every
  // `step` from `now` (now, now + step, ...) for a predictive controller.
  // horizon @throws std::invalid_argument when n < 0, or n > 1 and step <= 0.
  Setpoint setpoint(Time t) const;
  std::vector<Setpoint> horizon(Time now, Duration step, int n) const;

  Phase phase() const;
  // The current command is complete: take-off altitude reached, path flown, go-to target
  // reached, landed. Hold is never done.
  bool done() const;
  // Index (into the path given to fly_path) of the waypoint being flown to; path size when the
  // path is complete. Kept while another command interrupts the path (what resume() uses).
  std::size_t waypoint_index() const;
  std::size_t waypoint_count() const;

 private:
  // How the end of a leg is recognised on the estimate.
  enum class Arrival {
    kPass,       // within pass_radius (intermediate waypoint)
    kStop,       // within arrival_radius and slower than arrival_speed
    kTouchdown,  // within touchdown_height above the end and slower than arrival_speed
    kNever,      // hold
  };
  // One straight rest-to-rest leg with the velocity ramp.
  struct Leg {
    Eigen::Vector3d from = Eigen::Vector3d::Zero();  // [m] [enu]
    Eigen::Vector3d to = Eigen::Vector3d::Zero();    // [m] [enu]
    double yaw = 0;                                  // [rad]
    RampProfile ramp;                                // length, speeds and times
    Arrival arrival = Arrival::kStop;
    std::size_t waypoint = 0;  // index into path_ (kPath legs)
  };

  void start(Phase phase, Time now, std::vector<Leg> legs);
  Leg make_leg(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed, double yaw,
               Arrival arrival) const;
  bool arrived(const Leg& leg, const Eigen::Vector3d& p, const Eigen::Vector3d& v) const;
  // When leg `active_ + 1` starts (arrival on time, or at the latest update when it is late).
  Time next_start() const;
  static Setpoint sample(const Leg& leg, Time stamp, double tau);

  NavigatorConfig config_;
  Phase phase_ = Phase::kIdle;
  std::vector<Leg> legs_;           // the current command
  std::size_t active_ = 0;          // the leg being flown (or waited on)
  Time active_start_{};             // when it started
  bool arrived_ = false;            // arrival at its end detected ...
  Time arrived_at_{};               // ... at this update
  bool complete_ = false;           // the last leg ended and was arrived at
  Time last_update_{};              // the latest command or update time
  std::vector<PathWaypoint> path_;  // the last path given to fly_path
  std::size_t path_index_ = 0;      // the waypoint being flown to (or to resume to)
  bool has_path_ = false;
};

}  // namespace aerie::navigation
