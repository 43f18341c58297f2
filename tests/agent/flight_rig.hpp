// Test helpers for closed-loop SIL flights: a velocity-ramp straight-line trajectory (the
// navigator's job, written here only so the controller tests have references) and a Flyer that
// runs estimator + tracking controller (+ collision avoidance) on one SimHal at 100 Hz. The
// controller flies on the estimate only; tests compare against world truth.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "agent/control/collision_avoidance.hpp"
#include "agent/control/tracking_controller.hpp"
#include "agent/estimation/estimator_node.hpp"
#include "agent/navigation/setpoint.hpp"
#include "sim/sim_hal.hpp"

namespace aerie::control::testing {

// Straight lines through waypoints [enu], each flown from rest to rest with a trapezoidal speed
// profile (speed limit v, acceleration limit a; MBZIRC.md's ramp time), starting at t0 [s].
class RampTrajectory {
 public:
  RampTrajectory(std::vector<Eigen::Vector3d> waypoints, double v, double a, double t0 = 0,
                 double yaw = 0)
      : RampTrajectory(waypoints, std::vector<double>(waypoints.size(), v), a, t0, yaw) {}
  // With a speed limit per segment (speeds[i] from waypoint i to i + 1).
  RampTrajectory(std::vector<Eigen::Vector3d> waypoints, std::vector<double> speeds, double a,
                 double t0 = 0, double yaw = 0)
      : w_(std::move(waypoints)), speeds_(std::move(speeds)), a_(a), t0_(t0), yaw_(yaw) {
    double t = t0;
    for (std::size_t i = 0; i + 1 < w_.size(); ++i) {
      start_.push_back(t);
      t += duration((w_[i + 1] - w_[i]).norm(), speeds_[i]);
    }
    end_ = t;
  }
  double end() const { return end_; }
  const Eigen::Vector3d& last() const { return w_.back(); }

  // [s] to fly d metres from rest to rest at speed limit v (default: the first segment's).
  double duration(double d, double v = -1) const {
    if (v <= 0) v = speeds_.front();
    const double t_acc = v / a_, d_acc = v * t_acc / 2;
    return d < 2 * d_acc ? 2 * std::sqrt(d / a_) : 2 * t_acc + (d - 2 * d_acc) / v;
  }

  // The setpoint at t [s] (same clock as t0).
  navigation::Setpoint at(double t) const {
    navigation::Setpoint sp;
    sp.yaw = yaw_;
    if (w_.size() < 2 || t >= end_) {
      sp.position = w_.back();
      return sp;
    }
    if (t <= t0_) {
      sp.position = w_.front();
      return sp;
    }
    std::size_t i = 0;
    while (i + 1 < start_.size() && t >= start_[i + 1]) ++i;
    const Eigen::Vector3d d = w_[i + 1] - w_[i];
    const double len = d.norm();
    const Eigen::Vector3d u = len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::Zero();
    const double T = duration(len, speeds_[i]), tau = t - start_[i];
    // Peak speed (triangular profile when the segment is short).
    const double vp = std::min(speeds_[i], std::sqrt(len * a_));
    const double ta = vp / a_;
    double s, sd, sdd;
    if (tau < ta) {
      s = 0.5 * a_ * tau * tau, sd = a_ * tau, sdd = a_;
    } else if (tau < T - ta) {
      s = 0.5 * a_ * ta * ta + vp * (tau - ta), sd = vp, sdd = 0;
    } else {
      const double r = std::max(0.0, T - tau);
      s = len - 0.5 * a_ * r * r, sd = a_ * r, sdd = -a_;
    }
    sp.position = w_[i] + u * s;
    sp.velocity = u * sd;
    sp.acceleration = u * sdd;
    return sp;
  }

 private:
  std::vector<Eigen::Vector3d> w_;
  std::vector<double> speeds_;
  double a_, t0_, yaw_;
  std::vector<double> start_;
  double end_ = 0;
};

// One MAV's flight core for the tests: estimator on its HAL, controller at 100 Hz (every
// second estimate), optionally collision avoidance on the reference.
class Flyer {
 public:
  Flyer(sim::SimHal& hal, Executor& ex, const LocalFrame& frame, ControllerConfig cc = {},
        std::optional<AvoidanceConfig> ac = std::nullopt)
      : hal_(hal), ex_(ex), node_(hal, ex, frame), controller_(cc) {
    if (ac) avoidance_.emplace(*ac);
    node_.on_estimate = [this](const estimation::Estimate& e) { react(e); };
  }

  // Arms and starts flying `reference` (a function of executor time).
  void take_off(std::function<navigation::Setpoint(Time)> reference) {
    reference_ = std::move(reference);
    hal_.arm(true);
    controller_.reset();
    flying_ = true;
  }

  estimation::EstimatorNode& node() { return node_; }
  TrackingController& controller() { return controller_; }
  std::optional<CollisionAvoidance>& avoidance() { return avoidance_; }
  // Called after every control step with the (adjusted) setpoint for now.
  std::function<void(const estimation::Estimate&, const navigation::Setpoint&)> on_control;
  long avoidance_steps = 0;  // control steps with the avoidance active
  long updates = 0;          // controller updates
  double update_wall_s = 0;  // [s] wall time spent in TrackingController::update

 private:
  void react(const estimation::Estimate& e) {
    if (!flying_ || (++count_ % 2) != 0) return;
    const double step = controller_.config().horizon_step_s;
    const int n = static_cast<int>(std::lround(controller_.config().horizon_s / step));
    horizon_.clear();
    for (int k = 0; k <= n; ++k) {
      navigation::Setpoint sp = reference_(e.stamp + from_seconds(k * step));
      sp.stamp = e.stamp + from_seconds(k * step);
      horizon_.push_back(sp);
    }
    if (avoidance_) {
      horizon_ = avoidance_->adjust(e.stamp, e.position, e.velocity, horizon_);
      if (avoidance_->active()) ++avoidance_steps;
    }
    const double dt = last_ ? to_seconds(e.stamp - *last_) : 0.01;
    last_ = e.stamp;
    const auto c0 = std::chrono::steady_clock::now();
    const hal::AttitudeThrustCommand cmd = controller_.update(e, horizon_, dt);
    update_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    ++updates;
    hal_.command(cmd);
    if (on_control) on_control(e, horizon_.front());
  }

  sim::SimHal& hal_;
  Executor& ex_;
  estimation::EstimatorNode node_;
  TrackingController controller_;
  std::optional<CollisionAvoidance> avoidance_;
  std::function<navigation::Setpoint(Time)> reference_;
  std::vector<navigation::Setpoint> horizon_;
  std::optional<Time> last_;
  bool flying_ = false;
  long count_ = 0;
};

}  // namespace aerie::control::testing
