// The reference the navigator hands to the controller: where the MAV should be at one instant.
// All in the shared `enu` frame (SI units), like the estimator's output.
#pragma once

#include <Eigen/Core>

#include "protocol/time.hpp"

namespace aerie::navigation {

struct Setpoint {
  Time stamp;                                              // the instant this reference is for
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // [m] [enu]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // [m/s] [enu]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // [m/s^2] [enu] feed-forward
  double yaw = 0;  // [rad] heading about enu z, counter-clockwise from east
};

}  // namespace aerie::navigation
