#include "agent/landing/camera_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace aerie::landing {

using Model = hal::CameraIntrinsics::Model;

CameraModel::CameraModel(const hal::CameraIntrinsics& intrinsics, double max_view_angle_rad)
    : k_(intrinsics), max_angle_(max_view_angle_rad) {
  if (!(k_.width > 0 && k_.height > 0 && k_.fx > 0 && k_.fy > 0))
    throw std::invalid_argument("camera model: width, height, fx and fy must be positive");
  const double limit = k_.model == Model::kEquidistant ? std::numbers::pi : std::numbers::pi / 2;
  if (!(max_angle_ > 0 && max_angle_ < limit))
    throw std::invalid_argument("camera model: max_view_angle_rad must be in (0, " +
                                std::to_string(limit) + ")");
}

std::optional<Eigen::Vector3d> CameraModel::ray(double u, double v) const {
  const double xd = (u - k_.cx) / k_.fx, yd = (v - k_.cy) / k_.fy;
  if (k_.model == Model::kEquidistant) {
    const double theta = std::hypot(xd, yd);
    if (theta > max_angle_) return std::nullopt;
    const double s = theta < 1e-12 ? 1.0 : std::sin(theta) / theta;
    return Eigen::Vector3d(xd * s, yd * s, std::cos(theta));
  }
  // Pinhole with radial distortion: fixed-point inversion of x_d = x f(r^2) (converges for the
  // mild distortions of the camera presets).
  double x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1 + k_.k1 * r2 + k_.k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  if (std::atan(std::hypot(x, y)) > max_angle_) return std::nullopt;
  return Eigen::Vector3d(x, y, 1).normalized();
}

std::optional<Eigen::Vector2d> CameraModel::pixel(const Eigen::Vector3d& p, double margin) const {
  const double r = std::hypot(p.x(), p.y());
  const double theta = std::atan2(r, p.z());
  if (theta > max_angle_) return std::nullopt;
  double xd = 0, yd = 0;
  if (k_.model == Model::kEquidistant) {
    const double s = r < 1e-12 ? 1.0 / std::max(p.z(), 1e-12) : theta / r;
    xd = p.x() * s;
    yd = p.y() * s;
  } else {
    if (p.z() <= 0) return std::nullopt;
    const double x = p.x() / p.z(), y = p.y() / p.z();
    const double r2 = x * x + y * y;
    const double f = 1 + k_.k1 * r2 + k_.k2 * r2 * r2;
    xd = x * f;
    yd = y * f;
  }
  const Eigen::Vector2d px(k_.fx * xd + k_.cx, k_.fy * yd + k_.cy);
  if (px.x() < -margin || px.y() < -margin || px.x() > k_.width - 1 + margin ||
      px.y() > k_.height - 1 + margin)
    return std::nullopt;
  return px;
}

}  // namespace aerie::landing
