// A minimal waypoint pilot: flies one simulated MAV through its HAL alone (VIO odometry in,
// attitude/thrust commands out), a PD position loop at the odometry rate, without the autonomy
// stack. It exercises the world and the HAL's backends in simulator tests and benchmarks; it is
// not the agent's controller (agent/control/) and flies nothing real.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "agent/hal/hal.hpp"
#include "protocol/constants.hpp"

namespace aerie::sim {

class Pilot {
 public:
  // Waypoints in the odom frame [m]; after the last one it holds it, or lands if `land`.
  Pilot(hal::Hal& hal, std::vector<Eigen::Vector3d> waypoints, bool land = false,
        double speed = 2.0)
      : hal_(hal), waypoints_(std::move(waypoints)), land_(land), speed_(speed) {
    hal_.on_odometry([this](const hal::VioOdometry& o) { react(o); });
    hal_.arm(true);
  }

  std::size_t reached() const { return index_; }
  bool done() const { return index_ >= waypoints_.size(); }

 private:
  void react(const hal::VioOdometry& o) {
    constexpr double g = kG;
    if (!hal_.armed()) return;
    Eigen::Vector3d target = waypoints_.empty() ? o.position : waypoints_.back();
    if (index_ < waypoints_.size()) {
      target = waypoints_[index_];
      if ((target - o.position).norm() < 0.5) ++index_;
    }
    Eigen::Vector3d v_ref = (target - o.position) * 1.0;
    if (v_ref.norm() > speed_) v_ref *= speed_ / v_ref.norm();
    if (done() && land_) {
      v_ref = Eigen::Vector3d(0, 0, -0.5);
      slow_ = o.velocity.z() > -0.05 ? slow_ + 1 : 0;
      if (slow_ > 60) {
        hal_.arm(false);
        return;
      }
    }
    Eigen::Vector3d a = 2.0 * (v_ref - o.velocity);
    a.head<2>() = a.head<2>().cwiseMax(-3.0).cwiseMin(3.0);
    const Eigen::Matrix3d r = o.orientation.toRotationMatrix();
    const double yaw = std::atan2(r(1, 0), r(0, 0));
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double ax = c * a.x() + s * a.y(), ay = -s * a.x() + c * a.y();
    hal::AttitudeThrustCommand cmd;
    cmd.pitch_rad = std::atan2(ax, g + a.z()) / 0.78;
    cmd.roll_rad = -std::atan2(ay, g + a.z()) / 0.75;
    cmd.yaw_rad = 0.0;
    cmd.thrust_mps2 = std::clamp(g + a.z(), 0.0, 20.0) /
                      (std::cos(cmd.roll_rad * 0.75) * std::cos(cmd.pitch_rad * 0.78));
    hal_.command(cmd);
  }

  hal::Hal& hal_;
  std::vector<Eigen::Vector3d> waypoints_;
  bool land_;
  double speed_;
  std::size_t index_ = 0;
  int slow_ = 0;
};

}  // namespace aerie::sim
