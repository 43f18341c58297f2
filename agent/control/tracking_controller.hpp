// Trajectory tracking for a multirotor whose autopilot follows roll/pitch references with a
// first-order response and collective thrust directly (the HAL's AttitudeThrustCommand): the
// outer loop of the paper's MAV, run at 100 Hz on the estimator's state. Model (MBZIRC.md, ETH
// defaults): roll/pitch time constants 0.257/0.259 s, gains 0.75/0.78, linear drag, tilt limit
// 25 deg, mass-normalised thrust 5..20 m/s^2. An external-acceleration estimate (wind, payload
// mass) is fed forward, so a steady disturbance leaves no steady tracking error.
#pragma once

#include <Eigen/Core>
#include <span>

#include "agent/estimation/eskf.hpp"
#include "agent/hal/hal.hpp"
#include "agent/navigation/setpoint.hpp"

namespace aerie::control {

struct ControllerConfig {
  double roll_time_constant = 0.257;   // [s]
  double pitch_time_constant = 0.259;  // [s]
  double roll_gain = 0.75;             // [-] achieved / commanded
  double pitch_gain = 0.78;            // [-]
  double drag = 0.01;                  // [1/s] linear drag coefficient (per unit mass)
  double tilt_limit_rad = 0.436;       // [rad] 25 deg
  double thrust_min = 5.0;             // [m/s^2]
  double thrust_max = 20.0;            // [m/s^2]
  double horizon_s = 2.0;              // [s] prediction horizon
  double horizon_step_s = 0.1;         // [s] 20 steps
};

class TrackingController {
 public:
  explicit TrackingController(ControllerConfig config = {});

  // One control step. `reference` holds the setpoints at now, now + step, ... (as many as the
  // horizon has; at least one). `dt` [s] since the previous step (the disturbance estimate's
  // integration). Yaw is converted into the autopilot's `odom` heading with est.odom_yaw.
  // @pre reference non-empty, dt > 0.
  hal::AttitudeThrustCommand update(const estimation::Estimate& est,
                                    std::span<const navigation::Setpoint> reference, double dt);
  // Forgets the disturbance estimate and the previous commands (on the ground, after arming).
  void reset();
  // [m/s^2] [enu] the estimated external acceleration (wind, extra mass), for status and tests.
  Eigen::Vector3d disturbance() const;
};

}  // namespace aerie::control
