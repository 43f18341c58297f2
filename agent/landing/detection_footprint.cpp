#include "agent/landing/detection_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace aerie::landing {

namespace {

void check(const FootprintConfig& c) {
  if (!(c.max_range_m > 0) || !(c.max_off_axis_deg > 0))
    throw std::invalid_argument(
        "detection footprint: max_range_m and max_off_axis_deg must be positive");
  if (!(c.edge_margin_px >= 0) || !(c.min_height_m >= 0))
    throw std::invalid_argument(
        "detection footprint: edge_margin_px and min_height_m must not be negative");
}

}  // namespace

DetectionFootprint::DetectionFootprint(const CameraModel& camera,
                                       const Eigen::Isometry3d& world_from_camera, double deck_z_m,
                                       const FootprintConfig& config)
    : camera_(camera),
      config_(config),
      camera_from_world_(world_from_camera.inverse()),
      camera_position_(world_from_camera.translation()),
      deck_z_(deck_z_m) {
  check(config_);
  cos_off_axis_ = std::cos(config_.max_off_axis_deg * std::numbers::pi / 180);
  const double h = camera_position_.z() - deck_z_;
  reach_ = h >= config_.min_height_m && h < config_.max_range_m
               ? std::sqrt(config_.max_range_m * config_.max_range_m - h * h)
               : 0.0;
}

bool DetectionFootprint::contains(const Eigen::Vector2d& xy) const {
  if (!(reach_ > 0)) return false;
  const Eigen::Vector3d p(xy.x(), xy.y(), deck_z_);
  const Eigen::Vector3d d = p - camera_position_;
  if (d.squaredNorm() > config_.max_range_m * config_.max_range_m) return false;
  const Eigen::Vector3d c = camera_from_world_ * p;
  if (!(c.z() > 0) || c.z() < cos_off_axis_ * c.norm()) return false;
  return camera_.pixel(c, -config_.edge_margin_px).has_value();
}

NadirFootprint::NadirFootprint(const CameraModel& camera, const Eigen::Matrix3d& body_from_camera,
                               double height_m, double yaw_rad, const FootprintConfig& config,
                               double cell_m)
    : height_(height_m), yaw_(yaw_rad), cell_(cell_m) {
  check(config);
  if (!(cell_m > 0)) throw std::invalid_argument("nadir footprint: cell_m must be positive");
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * body_from_camera;
  world_from_camera.translation() = Eigen::Vector3d(0, 0, height_m);
  const DetectionFootprint f(camera, world_from_camera, 0.0, config);
  half_ = static_cast<int>(std::ceil(f.reach_m() / cell_m)) + 1;
  side_ = 2 * half_ + 1;
  inside_.assign(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_), 0);
  for (int j = 0; j < side_; ++j)
    for (int i = 0; i < side_; ++i)
      inside_[static_cast<std::size_t>(j * side_ + i)] =
          f.contains(Eigen::Vector2d((i - half_) * cell_m, (j - half_) * cell_m)) ? 1 : 0;
}

bool NadirFootprint::contains(const Eigen::Vector2d& offset) const {
  const long i = std::lround(offset.x() / cell_) + half_;
  const long j = std::lround(offset.y() / cell_) + half_;
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return false;
  return inside_[static_cast<std::size_t>(j * side_ + i)] != 0;
}

double NadirFootprint::area_m2() const {
  return static_cast<double>(std::count(inside_.begin(), inside_.end(), 1)) * cell_ * cell_;
}

}  // namespace aerie::landing
