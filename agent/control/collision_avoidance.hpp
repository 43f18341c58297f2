// Reactive collision avoidance: keeps at least `min_distance` to every other MAV whose odometry
// arrives over the bus (5 Hz, no intentions known), by modifying the navigator's reference
// before the tracking controller sees it. Obstacles are extrapolated at constant velocity from
// their last report and forgotten after `obstacle_timeout`.
//
// Method (horizontal plane; an obstacle more than `safe distance` above or below is ignored):
// the reference is shifted by an offset o(t) [enu, horizontal] with rate o' and acceleration
// o'' (so the adjusted setpoint is position + o, velocity + o', acceleration + o''). Each step:
//   1. Candidate own velocity v_c = reference velocity - return_gain * o (go back to the path).
//   2. For every obstacle: closest point of approach of the relative motion, r = own - obstacle
//      position, w = v_c - obstacle velocity, t* = clamp(-r.w / |w|^2, 0, lookahead), miss vector
//      m = r + w t*. If |m| < safe = min_distance + margin, the relative velocity must change by
//      (safe - m.n) / max(t*, min_time) along n, the direction of m biased towards the right of
//      w (n = unit(m + right_bias * right(w))). The right-hand bias is antisymmetric between the
//      two MAVs (w and m both flip sign), so in a symmetric head-on encounter both pass on their
//      left side of each other (each swerves right): no deadlock, no disagreement on the side.
//      Inside the safe distance a repulsive push r/|r| * repulsion_gain * (safe - d) /
//      (d - min_distance + 0.1) is added; it grows without bound towards min_distance.
//   3. v_c += responsibility * sum of the changes. The obstacle's reported velocity already
//      contains its own avoidance, so with the same algorithm on both (reciprocal) each takes
//      about half; against a MAV that does not react this one does nearly all of it.
//   3b. Safety net: the closing speed on each obstacle (radial) is cut to
//      sqrt(2 brake_accel (d - min_distance - brake_buffer)), the speed from which braking
//      stops in time (responsibility share of the excess).
//   4. o' follows v_c - reference velocity (first order, time constant `rate_time_constant_s`,
//      its rate limited to max_accel); o' is capped at max_speed.
// Both MAVs run this independently, with only each other's odometry.
//
// right_bias = 1 m: a MAV whose miss vector is less than about 1 m to the left still passes on
// the right; this keeps the chosen side stable while the miss vector is near zero (at 0.4 m a
// fast crossing flipped sides and came to 1.8 m; latching the side per conflict was worse still,
// as the two MAVs latched at different instants and disagreed).
// Limits: horizontal manoeuvres only (altitude untouched); no static obstacles; obstacles are
// points (min_distance is centre to centre); assumes the other MAV's report is in the same enu.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "agent/navigation/setpoint.hpp"
#include "protocol/time.hpp"

namespace aerie::control {

struct AvoidanceConfig {
  double min_distance = 2.0;           // [m] centre to centre, never to be violated
  double obstacle_timeout_s = 1.0;     // [s] forget an obstacle whose odometry is this old
  double margin = 1.0;                 // [m] planned clearance beyond min_distance
  double lookahead_s = 4.0;            // [s] conflicts further ahead are ignored (clamped)
  double min_time_s = 0.6;             // [s] a conflict is resolved over at least this long
  double right_bias = 1.0;             // [m] right-hand tie break of the passing side (hysteresis)
  double responsibility = 0.8;         // [-] share of the needed relative-velocity change taken
  double repulsion_gain = 1.0;         // [m/s] scale of the close-range push
  double return_gain = 0.4;            // [1/s] pull of the offset back to zero
  double max_speed = 5.0;              // [m/s] cap on the offset rate |o'|
  double max_accel = 3.5;              // [m/s^2] cap on the offset acceleration |o''|
  double rate_time_constant_s = 0.25;  // [s] o' towards its target
  double brake_accel = 2.0;   // [m/s^2] closing speed limit sqrt(2 brake_accel room), where
  double brake_buffer = 0.5;  // [m] room = distance - min_distance - brake_buffer
};

class CollisionAvoidance {
 public:
  explicit CollisionAvoidance(AvoidanceConfig config = {});

  // Another MAV's reported state [enu] at `stamp` (its header time).
  void observe(int id, Time stamp, const Eigen::Vector3d& position,
               const Eigen::Vector3d& velocity);
  // The reference adjusted for the obstacles known at `now`, given the MAV's own estimated
  // position and velocity [enu]. Returns `reference` unchanged when nothing is near.
  // Call once per control step (it integrates the offset over the time since the last call).
  navigation::Setpoint adjust(Time now, const Eigen::Vector3d& position,
                              const Eigen::Vector3d& velocity,
                              const navigation::Setpoint& reference);
  // The same for a horizon (reference[0] at now, later ones at their stamps): one adjust() step
  // for reference[0]; the later setpoints get the offset extrapolated at its current rate.
  // @pre reference non-empty.
  std::vector<navigation::Setpoint> adjust(Time now, const Eigen::Vector3d& position,
                                           const Eigen::Vector3d& velocity,
                                           std::span<const navigation::Setpoint> reference);
  // Distance [m] to the nearest known obstacle at `now` (infinity when none).
  double nearest(Time now, const Eigen::Vector3d& position) const;
  // True while the last adjust() changed the reference.
  bool active() const { return active_; }
  // [m] [enu] the current horizontal offset of the reference.
  Eigen::Vector2d offset() const { return o_; }

 private:
  struct Obstacle {
    Time stamp;
    Eigen::Vector3d position, velocity;
  };
  AvoidanceConfig cfg_;
  std::map<int, Obstacle> obstacles_;
  Eigen::Vector2d o_ = Eigen::Vector2d::Zero(), o_rate_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d o_accel_ = Eigen::Vector2d::Zero();
  std::optional<Time> last_;
  bool active_ = false;
};

}  // namespace aerie::control
