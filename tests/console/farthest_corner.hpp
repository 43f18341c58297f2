// The console tests' edit of an arena: the corner of a ring farthest from the ring's centre (the
// mean of its corners), and where it goes when pushed outwards.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace aerie::console {

struct FarCorner {
  std::size_t index = 0;
  Eigen::Vector2d pushed{0, 0};  // the corner moved `metres` away from the centre
};

// @pre ring is not empty.
inline FarCorner farthest_corner(const std::vector<Eigen::Vector2d>& ring, double metres) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : ring) centre += p;
  centre /= static_cast<double>(ring.size());
  FarCorner out;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if ((ring[i] - centre).norm() > (ring[out.index] - centre).norm()) out.index = i;
  out.pushed = ring[out.index] + metres * (ring[out.index] - centre).normalized();
  return out;
}

}  // namespace aerie::console
