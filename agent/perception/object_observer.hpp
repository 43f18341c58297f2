// Detections of a camera frame located in 3-D: the agent's entry point to perception. For each
// frame it runs the Detector (built for the frame's intrinsics, rebuilt when they change) and
// puts every small disc and large object on the ground plane with the two-point inverse
// projection, the plane normal from the MAV's attitude, then into `enu` with the camera's
// mounting and the MAV's position. `aerie detect` calls locate() on the same detections.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "agent/hal/hal.hpp"
#include "agent/perception/detector.hpp"
#include "agent/perception/perception_params.hpp"

namespace aerie::perception {

struct Observation {
  Detection detection;
  Eigen::Vector3d camera_m = Eigen::Vector3d::Zero();  // [m] [camera] object centre
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();     // [m] [enu] (observe() only)
};

// The small discs and large objects of `detections` located on the plane of normal
// `normal_camera` (camera frame): the mean of the two-point solution of each. Outliers, and
// detections whose points do not undistort or whose geometry is degenerate, are left out.
std::vector<Observation> locate(const std::vector<Detection>& detections,
                                const Eigen::Vector3d& normal_camera);

// The distance along the optical axis from a camera at `camera_height_m` over the ground to the
// ground plane of normal `normal_camera`, for the detector's size gates. Returns camera_height_m
// when the axis is nearly parallel to the ground.
double distance_along_axis(double camera_height_m, const Eigen::Vector3d& normal_camera);

class ObjectObserver {
 public:
  explicit ObjectObserver(PerceptionConfig config);

  // The objects of `frame` (its image must match its intrinsics). Not thread-safe: it keeps the
  // detector of the last frame's intrinsics. The MAV's pose at the frame's
  // stamp: `enu_from_body`, `body_in_enu` [m]; `ground_height_m`: the ground's enu z [m].
  // @throws std::invalid_argument for a frame without an image, of the wrong size, or a camera
  //         not above the ground.
  std::vector<Observation> observe(const hal::CameraFrame& frame,
                                   const Eigen::Quaterniond& enu_from_body,
                                   const Eigen::Vector3d& body_in_enu, double ground_height_m,
                                   Resolution resolution);

 private:
  PerceptionConfig config_;
  std::unique_ptr<Detector> detector_;  // for the intrinsics of the last frame
};

}  // namespace aerie::perception
