// From a detection in the image to the object's position: undistortion of image points, the
// paper's two-point inverse projection onto the ground plane (known object size, plane normal
// from the attitude; "Object Detection, Tracking, and Servoing", eq. for lambda_1, lambda_2), and
// the camera extrinsics to `enu`. Eigen only: no image is touched.
//
// Frames: `camera` is the OpenCV camera frame (x right, y down, z along the optical axis);
// `body` and `enu` as in agent/hal/hal.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "agent/hal/hal.hpp"

namespace aerie::perception {

// Normalised image coordinates (x / z, y / z in the camera frame) of the distorted pixel (u, v),
// by inverting the camera model (kPinholeRadial: fixed-point iteration of
// x_d = x (1 + k1 r^2 + k2 r^4); kEquidistant: r = tan(theta)). Empty where the model does not
// invert (fisheye beyond 90 deg, or the radial iteration diverging).
std::optional<Eigen::Vector2d> undistort_point(const hal::CameraIntrinsics& k, double u, double v);

// The distorted pixel of a camera-frame point (the camera model forwards). Empty behind the
// camera.
std::optional<Eigen::Vector2d> project_point(const hal::CameraIntrinsics& k,
                                             const Eigen::Vector3d& p_camera);

// The two points p1 = lambda1 (u1n, 1), p2 = lambda2 (u2n, 1) [m] [camera] that lie on one plane
// of normal `normal_camera` (any length, either sign) and are `distance_m` apart. Empty when the
// geometry is degenerate (the two rays coincide, or one is parallel to the plane).
struct PointPair {
  Eigen::Vector3d p1, p2;
  Eigen::Vector3d mid() const { return (p1 + p2) / 2; }
};
std::optional<PointPair> two_point_inverse_projection(const Eigen::Vector2d& u1n,
                                                      const Eigen::Vector2d& u2n,
                                                      const Eigen::Vector3d& normal_camera,
                                                      double distance_m);

// The ground normal (enu z) in the camera frame of a camera mounted by `body_from_camera` on a
// MAV with attitude `enu_from_body`.
Eigen::Vector3d ground_normal_in_camera(const Eigen::Quaterniond& enu_from_body,
                                        const Eigen::Quaterniond& body_from_camera);

// A camera-frame point [m] in `enu`: p_enu = enu_from_body (body_from_camera p + camera_in_body)
// + body_in_enu.
Eigen::Vector3d camera_to_enu(const Eigen::Vector3d& p_camera,
                              const Eigen::Quaterniond& body_from_camera,
                              const Eigen::Vector3d& camera_in_body,
                              const Eigen::Quaterniond& enu_from_body,
                              const Eigen::Vector3d& body_in_enu);

}  // namespace aerie::perception
