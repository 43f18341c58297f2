// The camera's projection as the perception pipeline needs it: pixel <-> unit ray in the OpenCV
// camera frame (x right, y down, z along the optical axis), for both models of
// hal::CameraIntrinsics: the equidistant fisheye (r_d = f theta) and the pinhole with radial
// distortion (x_d = x (1 + k1 r^2 + k2 r^4)). Rays beyond `max_view_angle_rad` from the axis are
// outside the image (the fisheye's black ring); pixels are OpenCV's (centres at integers).
// Stateless after construction; every call is thread-safe.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "agent/hal/hal.hpp"

namespace aerie::landing {

class CameraModel {
 public:
  // @throws std::invalid_argument unless width, height, fx, fy > 0 and
  //         0 < max_view_angle_rad < pi/2 (a pinhole) or < pi (a fisheye).
  CameraModel(const hal::CameraIntrinsics& intrinsics, double max_view_angle_rad);

  const hal::CameraIntrinsics& intrinsics() const { return k_; }
  double max_view_angle_rad() const { return max_angle_; }

  // Unit ray [camera frame] through pixel (u, v) [px]; nullopt beyond the maximum view angle.
  std::optional<Eigen::Vector3d> ray(double u, double v) const;
  // Pixel [px] of a camera-frame point (any scale); nullopt behind the camera, beyond the maximum
  // view angle, or outside the image by more than `margin_px`.
  std::optional<Eigen::Vector2d> pixel(const Eigen::Vector3d& p_camera, double margin_px = 0) const;

 private:
  hal::CameraIntrinsics k_;
  double max_angle_;
};

}  // namespace aerie::landing
