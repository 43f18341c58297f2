#include "coverage/flight_time.hpp"

#include <cmath>

namespace aerie::coverage {

double segment_time(double d, const Kinematics& k) {
  if (d <= 0) return 0;
  const double t_acc = k.speed / k.acceleration;
  const double d_acc = k.speed * t_acc / 2;
  return d < 2 * d_acc ? 2 * std::sqrt(d / k.acceleration) : 2 * t_acc + (d - 2 * d_acc) / k.speed;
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
