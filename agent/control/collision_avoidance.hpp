// Reactive collision avoidance: keeps at least `min_distance` to every other MAV whose odometry
// arrives over the bus (5 Hz, no intentions known), by modifying the navigator's reference
// before the tracking controller sees it. Obstacles are extrapolated at constant velocity from
// their last report and forgotten after `obstacle_timeout`.
#pragma once

#include <Eigen/Core>
#include <map>

#include "agent/navigation/setpoint.hpp"
#include "protocol/time.hpp"

namespace aerie::control {

struct AvoidanceConfig {
  double min_distance = 2.0;        // [m] centre to centre, never to be violated
  double obstacle_timeout_s = 1.0;  // [s] forget an obstacle whose odometry is this old
};

class CollisionAvoidance {
 public:
  explicit CollisionAvoidance(AvoidanceConfig config = {});

  // Another MAV's reported state [enu] at `stamp` (its header time).
  void observe(int id, Time stamp, const Eigen::Vector3d& position,
               const Eigen::Vector3d& velocity);
  // The reference adjusted for the obstacles known at `now`, given the MAV's own estimated
  // position and velocity [enu]. Returns `reference` unchanged when nothing is near.
  navigation::Setpoint adjust(Time now, const Eigen::Vector3d& position,
                              const Eigen::Vector3d& velocity,
                              const navigation::Setpoint& reference);
  // Distance [m] to the nearest known obstacle at `now` (infinity when none).
  double nearest(Time now, const Eigen::Vector3d& position) const;
  // True while the last adjust() changed the reference.
  bool active() const;
};

}  // namespace aerie::control
