// The flight-time model of the waypoint navigator: straight segments flown with a velocity ramp,
// stopping at every waypoint (../shared/data/MBZIRC.md, "Control").
#pragma once

#include <Eigen/Core>
#include <vector>

namespace aerie::coverage {

struct Kinematics {
  double speed = 2.0;         // [m/s] cruise speed limit, > 0
  double acceleration = 4.0;  // [m/s^2] acceleration limit, > 0
};

// [s] to fly `distance` [m] from rest to rest: accelerate, cruise, decelerate; a triangle profile
// when too short to reach cruise speed.
//   t_acc = v/a; d_acc = v t_acc / 2; t = d < 2 d_acc ? 2 sqrt(d/a) : 2 t_acc + (d - 2 d_acc)/v
double segment_time(double distance, const Kinematics& k);

// [s] along a polyline, stopping at every vertex.
double path_time(const std::vector<Eigen::Vector2d>& path, const Kinematics& k);

// [m] length of a polyline.
double path_length(const std::vector<Eigen::Vector2d>& path);

}  // namespace aerie::coverage
