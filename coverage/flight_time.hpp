// The flight-time model of the waypoint navigator: straight segments flown with the velocity ramp
// of protocol/ramp_profile.hpp (the navigator's own), stopping at every waypoint.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace aerie::coverage {

struct Kinematics {
  double speed = 2.0;         // [m/s] cruise speed limit, > 0
  double acceleration = 4.0;  // [m/s^2] acceleration limit, > 0
};

// [s] to fly `distance` [m] from rest to rest: the duration of protocol/ramp_profile.hpp's
// velocity ramp (0 for a distance <= 0).
double segment_time(double distance, const Kinematics& k);

// [s] along a polyline, stopping at every vertex.
double path_time(const std::vector<Eigen::Vector2d>& path, const Kinematics& k);

// [m] length of a polyline.
double path_length(const std::vector<Eigen::Vector2d>& path);

}  // namespace aerie::coverage
