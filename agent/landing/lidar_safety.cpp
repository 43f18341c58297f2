#include "agent/landing/lidar_safety.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aerie::landing {

Eigen::Vector3d beam_contact(const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude,
                             double range_m) {
  return position + attitude * Eigen::Vector3d(0, 0, -range_m);
}

LidarSafety::LidarSafety(SafetyConfig config) : config_(config) {
  if (!(config_.over_deck_threshold > 0) || !(config_.beam_threshold > 0) ||
      !(config_.deck_half_size_m > 0) || !(config_.deck_height_sigma_m > 0) ||
      !(config_.range_sigma_m > 0))
    throw std::invalid_argument("lidar safety: thresholds, deck size and sigmas must be positive");
}

SafetyResult LidarSafety::check(const SafetyInput& in) const {
  const SafetyConfig& c = config_;
  SafetyResult r;
  const Eigen::Matrix2d extent =
      Eigen::Matrix2d::Identity() * (c.deck_half_size_m * c.deck_half_size_m / 3);
  const Eigen::Matrix2d s2 = in.mav_covariance.topLeftCorner<2, 2>() + in.deck_covariance + extent;
  const Eigen::Vector2d r2 = in.mav_position.head<2>() - in.deck_position;
  r.over_deck_distance = std::sqrt(r2.dot(s2.ldlt().solve(r2)));
  r.over_deck = r.over_deck_distance <= c.over_deck_threshold;
  if (!in.range_valid || !std::isfinite(in.range_m)) {
    r.beam_distance = std::numeric_limits<double>::infinity();
    return r;
  }
  r.contact = beam_contact(in.mav_position, in.attitude, in.range_m);
  const Eigen::Vector3d beam = in.attitude * Eigen::Vector3d(0, 0, -1);
  Eigen::Matrix3d s3 =
      in.mav_covariance + c.range_sigma_m * c.range_sigma_m * beam * beam.transpose();
  s3.topLeftCorner<2, 2>() += in.deck_covariance + extent;
  s3(2, 2) += c.deck_height_sigma_m * c.deck_height_sigma_m;
  const Eigen::Vector3d r3 =
      r.contact - Eigen::Vector3d(in.deck_position.x(), in.deck_position.y(), in.deck_z_m);
  r.beam_distance = std::sqrt(r3.dot(s3.ldlt().solve(r3)));
  r.beam_on_deck = r.beam_distance <= c.beam_threshold;
  return r;
}

}  // namespace aerie::landing
