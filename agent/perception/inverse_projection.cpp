#include "agent/perception/inverse_projection.hpp"

#include <cmath>
#include <numbers>

namespace aerie::perception {

using Model = hal::CameraIntrinsics::Model;

std::optional<Eigen::Vector2d> undistort_point(const hal::CameraIntrinsics& k, double u, double v) {
  const double xd = (u - k.cx) / k.fx, yd = (v - k.cy) / k.fy;
  if (k.model == Model::kEquidistant) {
    const double theta = std::hypot(xd, yd);
    if (theta >= std::numbers::pi / 2 - 1e-6) return std::nullopt;
    const double s = theta < 1e-12 ? 1.0 : std::tan(theta) / theta;
    return Eigen::Vector2d(xd * s, yd * s);
  }
  double x = xd, y = yd;
  for (int i = 0; i < 40; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1 + k.k1 * r2 + k.k2 * r2 * r2;
    if (!(f > 1e-3)) return std::nullopt;
    x = xd / f;
    y = yd / f;
  }
  // Accept only a converged inverse.
  const double r2 = x * x + y * y;
  const double f = 1 + k.k1 * r2 + k.k2 * r2 * r2;
  if (std::hypot(x * f - xd, y * f - yd) > 1e-6 * (1 + std::hypot(xd, yd))) return std::nullopt;
  return Eigen::Vector2d(x, y);
}

std::optional<Eigen::Vector2d> project_point(const hal::CameraIntrinsics& k,
                                             const Eigen::Vector3d& p) {
  if (p.z() <= 1e-9) return std::nullopt;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r = std::hypot(x, y);
  double s = 1;
  if (k.model == Model::kEquidistant) {
    s = r < 1e-12 ? 1.0 : std::atan(r) / r;
  } else {
    const double r2 = r * r;
    s = 1 + k.k1 * r2 + k.k2 * r2 * r2;
  }
  return Eigen::Vector2d(k.fx * x * s + k.cx, k.fy * y * s + k.cy);
}

std::optional<PointPair> two_point_inverse_projection(const Eigen::Vector2d& u1n,
                                                      const Eigen::Vector2d& u2n,
                                                      const Eigen::Vector3d& normal_camera,
                                                      double distance_m) {
  const Eigen::Vector3d a(u1n.x(), u1n.y(), 1), b(u2n.x(), u2n.y(), 1);
  const Eigen::Vector3d n = normal_camera.normalized();
  const double na = n.dot(a), nb = n.dot(b);
  // kappa = || (n.u2n) u1n - (n.u1n) u2n ||; lambda1 = m |n.u2n| / kappa, lambda2 = m |n.u1n| /
  // kappa.
  const double kappa = (nb * a - na * b).norm();
  if (!(kappa > 1e-12) || std::abs(na) < 1e-9 || std::abs(nb) < 1e-9) return std::nullopt;
  const double l1 = distance_m * std::abs(nb) / kappa;
  const double l2 = distance_m * std::abs(na) / kappa;
  return PointPair{l1 * a, l2 * b};
}

Eigen::Vector3d ground_normal_in_camera(const Eigen::Quaterniond& enu_from_body,
                                        const Eigen::Quaterniond& body_from_camera) {
  return (enu_from_body * body_from_camera).conjugate() * Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d camera_to_enu(const Eigen::Vector3d& p_camera,
                              const Eigen::Quaterniond& body_from_camera,
                              const Eigen::Vector3d& camera_in_body,
                              const Eigen::Quaterniond& enu_from_body,
                              const Eigen::Vector3d& body_in_enu) {
  return enu_from_body * (body_from_camera * p_camera + camera_in_body) + body_in_enu;
}

}  // namespace aerie::perception
