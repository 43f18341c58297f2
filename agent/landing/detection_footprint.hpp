// Where the detector finds the deck in one frame: the part of the deck plane in which a deck
// centre would be detected, from the camera model, the camera's pose and the detection range
// the detector reaches on the renderer's frames (tests/agent/landing/detection_footprint_test.cpp
// measures it). The tracker's negative information uses it (a frame without a detection
// down-weights the particles inside), the search planner its nadir version at a hover point.
//
// A deck centre at (x, y) on the deck plane is inside when
//   - the camera is at least min_height_m over the deck plane,
//   - the slant range from the camera to it is at most max_range_m,
//   - it lies within max_off_axis_deg of the optical axis, and
//   - it projects into the image at least edge_margin_px inside its border (and inside the
//     fisheye's image circle).
// The defaults hold the deck where the detector found it in 96 % of 1200 rendered frames (level
// within 3 deg, 3-10 m over the deck, lighting changes; detection_footprint_test.cpp).
// Stateless after construction; thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "agent/landing/camera_model.hpp"

namespace aerie::landing {

struct FootprintConfig {
  double max_range_m = 12;       // [m] camera to deck centre
  double max_off_axis_deg = 55;  // [deg] from the optical axis
  double min_height_m = 1.0;     // [m] camera over the deck plane
  double edge_margin_px = 30;    // [px] the deck centre this far inside the image's border
};

class DetectionFootprint {
 public:
  // @pre `camera` outlives this object. `world_from_camera`: OpenCV camera frame -> arena enu;
  // `deck_z_m` [m] [enu]: the deck plane.
  // @throws std::invalid_argument for a non-positive range or angle, or a negative margin or
  // height.
  DetectionFootprint(const CameraModel& camera, const Eigen::Isometry3d& world_from_camera,
                     double deck_z_m, const FootprintConfig& config);

  // Would a deck centred at `xy` [m] [enu] be detected in this frame?
  bool contains(const Eigen::Vector2d& xy) const;
  // Horizontal distance [m] from the camera beyond which nothing is inside.
  double reach_m() const { return reach_; }
  const Eigen::Vector3d& camera_position() const { return camera_position_; }

 private:
  const CameraModel& camera_;
  FootprintConfig config_;
  Eigen::Isometry3d camera_from_world_;
  Eigen::Vector3d camera_position_;
  double deck_z_, cos_off_axis_, reach_;
};

// The footprint of a level camera hovering at a height over the deck plane, as a grid relative
// to the hover point, for the search planner: the same test as DetectionFootprint, evaluated
// once per cell centre.
class NadirFootprint {
 public:
  // The camera `height_m` over the deck plane, the body level at `yaw_rad` [enu, from east],
  // mounted `body_from_camera`; cells of `cell_m`. @throws as DetectionFootprint, and for a
  // non-positive cell.
  NadirFootprint(const CameraModel& camera, const Eigen::Matrix3d& body_from_camera,
                 double height_m, double yaw_rad, const FootprintConfig& config,
                 double cell_m = 0.5);

  // Is a deck at `offset` [m] [enu] from the point under the camera inside?
  bool contains(const Eigen::Vector2d& offset) const;
  double reach_m() const { return half_ * cell_; }
  double height_m() const { return height_; }
  double yaw_rad() const { return yaw_; }
  // Area [m^2] of the cells inside.
  double area_m2() const;

 private:
  double height_, yaw_, cell_;
  int half_ = 0, side_ = 0;
  std::vector<char> inside_;
};

}  // namespace aerie::landing
