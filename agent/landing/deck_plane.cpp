#include "agent/landing/deck_plane.hpp"

namespace aerie::landing {

Eigen::Isometry3d nadir_pose(double height_m) {
  // Camera x right = east, y down = south, z forward = down.
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(0, 0, height_m);
  return t;
}

DeckPlane::DeckPlane(const CameraModel& camera, const Eigen::Isometry3d& world_from_camera,
                     double deck_z_m)
    : camera_(camera),
      world_r_camera_(world_from_camera.linear()),
      camera_from_world_(world_from_camera.inverse()),
      camera_position_(world_from_camera.translation()),
      deck_z_(deck_z_m) {}

std::optional<Eigen::Vector2d> DeckPlane::to_deck(double u, double v, double max_range) const {
  const auto ray = camera_.ray(u, v);
  if (!ray) return std::nullopt;
  const Eigen::Vector3d d = world_r_camera_ * *ray;
  if (std::abs(d.z()) < 1e-9) return std::nullopt;
  const double lambda = (deck_z_ - camera_position_.z()) / d.z();
  if (!(lambda > 0 && lambda < max_range)) return std::nullopt;
  return (camera_position_ + lambda * d).head<2>();
}

std::optional<Eigen::Vector2d> DeckPlane::to_pixel(const Eigen::Vector2d& xy, double margin) const {
  return camera_.pixel(camera_from_world_ * Eigen::Vector3d(xy.x(), xy.y(), deck_z_), margin);
}

}  // namespace aerie::landing
