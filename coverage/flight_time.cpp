#include "coverage/flight_time.hpp"

#include "protocol/ramp_profile.hpp"

namespace aerie::coverage {

double segment_time(double d, const Kinematics& k) {
  return ramp_profile(d, k.speed, k.acceleration).duration;
}

double path_time(const std::vector<Eigen::Vector2d>& path, const Kinematics& k) {
  double t = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    t += segment_time((path[i] - path[i - 1]).norm(), k);
  return t;
}

double path_length(const std::vector<Eigen::Vector2d>& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

}  // namespace aerie::coverage
