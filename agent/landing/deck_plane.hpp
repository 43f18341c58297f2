// Reprojection between the image and the platform's deck plane: the deck is horizontal at a known
// height, so a pixel's ray meets it in one point of the arena frame, and a deck point has one
// pixel. `world_from_camera` (OpenCV camera frame -> arena enu) comes from the estimator's
// position and attitude and the camera's mounting (or, for saved frames, a nadir camera at the
// given height over the deck). Thread-safe; holds a reference to the camera model.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "agent/landing/camera_model.hpp"

namespace aerie::landing {

// A nadir camera `height_m` above the deck plane z = 0 over the arena origin, image up along
// arena +y (north): the pose `aerie detect --ch1` assumes.
Eigen::Isometry3d nadir_pose(double height_m);

class DeckPlane {
 public:
  // @pre `camera` outlives this object. `deck_z_m` [m] [enu]: height of the deck plane.
  DeckPlane(const CameraModel& camera, const Eigen::Isometry3d& world_from_camera, double deck_z_m);

  // Deck point [m] [enu x, y] seen at pixel (u, v); nullopt when the ray misses the plane (beyond
  // the view angle, parallel to it, or pointing away) or meets it farther than `max_range_m`.
  std::optional<Eigen::Vector2d> to_deck(double u, double v, double max_range_m = 200) const;
  // Pixel of deck point (x, y) [m] [enu]; nullopt when it is not in the image (see
  // CameraModel::pixel).
  std::optional<Eigen::Vector2d> to_pixel(const Eigen::Vector2d& xy, double margin_px = 0) const;
  // Height [m] of the camera over the deck plane (negative below it).
  double height() const { return camera_position_.z() - deck_z_; }
  const Eigen::Vector3d& camera_position() const { return camera_position_; }
  const CameraModel& camera() const { return camera_; }

 private:
  const CameraModel& camera_;
  Eigen::Matrix3d world_r_camera_;
  Eigen::Isometry3d camera_from_world_;
  Eigen::Vector3d camera_position_;
  double deck_z_;
};

}  // namespace aerie::landing
