// Trajectory tracking for a multirotor whose autopilot follows roll/pitch references with a
// first-order response and collective thrust directly (the HAL's AttitudeThrustCommand): the
// outer loop of the paper's MAV, run at 100 Hz on the estimator's state. Model (MBZIRC.md, ETH
// defaults): roll/pitch time constants 0.257/0.259 s, gains 0.75/0.78, linear drag, tilt limit
// 25 deg, mass-normalised thrust 5..20 m/s^2. An external-acceleration estimate (wind, payload
// mass) is fed forward, so a steady disturbance leaves no steady tracking error.
//
// Design: linear model predictive control, one decoupled QP per axis (the paper's NMPC
// linearised about hover, which is what the ETH linear MPC does too):
//   * Horizontal axes, in the heading frame (enu rotated by the estimated yaw, x forward, y
//     left): state (p, v, a) with p' = v, v' = a - drag v + d, a' = (u - a) / tau, where a is
//     the horizontal specific force the current tilt produces, u the one the MPC asks for and
//     tau the pitch (x) or roll (y) time constant. The roll/pitch command is the angle that
//     produces u, divided by the autopilot gain, so the achieved angle is the desired one.
//   * Vertical axis: state (p, v) with v' = u - drag v + d (thrust acts at once).
// Exact zero-order-hold discretisation at horizon_step_s; horizon_s / horizon_step_s steps.
// Cost: sum over the horizon of q (x_k - x_ref_k)^2 per state plus r (u_k - u_ref_k)^2 where
// u_ref is the input that keeps the reference exactly (feed-forward acceleration + drag - d),
// so the optimum with a perfect model and a feasible reference is zero error. Inputs are
// boxed by the achievable tilt (gain * tilt_limit) and the thrust range; the condensed
// box-constrained QP (20 variables) is solved exactly by solve_box_qp below. Receding horizon:
// the first input is applied, re-solved every update().
//
// Disturbance observer: per enu axis, v_hat' = a_model + d + l1 (v - v_hat), d' = l2 (v - v_hat)
// with a_model = thrust_cmd * (R_est e_z) - g e_z - drag v (the nominal-mass model). d absorbs
// wind drag, payload mass (a heavier MAV accelerates less per commanded thrust), attitude
// estimate bias and the autopilot's gain errors. Poles both at -observer_bandwidth.
#pragma once

#include <Eigen/Core>
#include <optional>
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
  // [rad] 25 deg: the autopilot clamps its roll/pitch *reference* to this, so the achievable
  // angle is gain * tilt_limit_rad; commands never exceed it.
  double tilt_limit_rad = 0.436;
  double thrust_min = 5.0;      // [m/s^2]
  double thrust_max = 20.0;     // [m/s^2]
  double horizon_s = 2.0;       // [s] prediction horizon
  double horizon_step_s = 0.1;  // [s] 20 steps
  // MPC weights (per unit squared error) and input weights.
  double q_position = 30.0;     // [1/m^2] horizontal
  double q_velocity = 4.0;      // [s^2/m^2]
  double q_acceleration = 0.0;  // [s^4/m^2] on the tilt-produced acceleration
  double r_input = 1.0;         // [s^4/m^2]
  double q_position_z = 30.0;
  double q_velocity_z = 6.0;
  double r_input_z = 1.0;
  double input_margin = 0.95;        // [-] of the achievable tilt used by the MPC
  double thrust_floor_margin = 0.2;  // [m/s^2] the MPC's vertical input stays this above thrust_min
  double observer_bandwidth = 2.0;   // [rad/s]
  double disturbance_limit = 8.0;    // [m/s^2] per axis, the estimate is clamped to it
};

// Solves min 0.5 u'Hu + g'u subject to lb <= u <= ub for a symmetric positive definite H
// (small, dense): an active-set iteration from the clipped unconstrained optimum, polished by
// projected coordinate descent until the KKT conditions hold to `tolerance` (gradient units).
// @pre H SPD, lb <= ub elementwise. Returns the minimiser (feasible always).
Eigen::VectorXd solve_box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                             const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                             double tolerance = 1e-9);

// One axis of the MPC (exposed for tests): x_{k+1} = A x_k + B u_k + E d.
class AxisMpc {
 public:
  // Continuous model x' = Ac x + Bc u + Ec d, weights q (per state), r; discretised at step_s.
  AxisMpc(const Eigen::MatrixXd& Ac, const Eigen::VectorXd& Bc, const Eigen::VectorXd& Ec,
          const Eigen::VectorXd& q, double r, double step_s, int steps);
  // The input sequence [steps] for state x0, disturbance d, references x_ref (steps x n, row k
  // the state wanted after step k+1) and u_ref [steps], within [lb, ub].
  Eigen::VectorXd solve(const Eigen::VectorXd& x0, double d, const Eigen::MatrixXd& x_ref,
                        const Eigen::VectorXd& u_ref, double lb, double ub) const;
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::VectorXd& B() const { return B_; }
  const Eigen::VectorXd& E() const { return E_; }
  int steps() const { return steps_; }

 private:
  int n_, steps_;
  Eigen::MatrixXd A_;
  Eigen::VectorXd B_, E_;
  Eigen::MatrixXd Phi_, Gamma_;  // predicted states = Phi x0 + Gamma U + Psi d
  Eigen::VectorXd Psi_, Qbar_;
  Eigen::MatrixXd H_, GtQ_;
  double r_;
};

class TrackingController {
 public:
  explicit TrackingController(ControllerConfig config = {});

  // One control step. `reference` holds the setpoints at now, now + step, ... (as many as the
  // horizon has; at least one; missing later ones are the last one held). `dt` [s] since the
  // previous step (the disturbance estimate's integration). Yaw is converted into the
  // autopilot's `odom` heading with est.odom_yaw (odom yaw = enu yaw + psi).
  // @pre reference non-empty, its stamps horizon_step_s apart from reference[0] (= now), dt > 0.
  hal::AttitudeThrustCommand update(const estimation::Estimate& est,
                                    std::span<const navigation::Setpoint> reference, double dt);
  // Forgets the disturbance estimate and the previous commands. Call after arming, right before
  // the take-off reference starts: while the MAV stands on the ground the ground reaction looks
  // like an upward disturbance to the observer (the estimate would wind up towards
  // disturbance_limit if the controller ran long on the ground with a reference below it).
  void reset();
  // [m/s^2] [enu] the estimated external acceleration (wind, extra mass), for status and tests.
  Eigen::Vector3d disturbance() const { return d_hat_; }
  const ControllerConfig& config() const { return cfg_; }
  // Steps of the horizon: round(horizon_s / horizon_step_s).
  int steps() const { return steps_; }

 private:
  ControllerConfig cfg_;
  AxisMpc x_, y_, z_;
  int steps_;
  // Observer state [enu] and the last command (thrust [m/s^2], attitude applied).
  bool initialized_ = false;
  Eigen::Vector3d v_hat_ = Eigen::Vector3d::Zero(), d_hat_ = Eigen::Vector3d::Zero();
  double last_thrust_ = 0;
  double last_fz_ = 0;  // [m/s^2] vertical specific force asked for last step
};

}  // namespace aerie::control
