// The descent's safety check on the lidar (paper "Finite State Machine": the landing is aborted
// when the range finder does not see the deck below). The beam (body -z from the body origin)
// meets the ground at the contact point c = p + R (0, 0, -range) [enu]. Two Mahalanobis tests
// against the tracked deck, both must pass:
//   * MAV over the deck, 2-D: r = p_xy - deck_xy, S2 = P_xy + D + E, sqrt(r' S2^-1 r) <=
//     over_deck_threshold (1.0);
//   * beam hits the deck, 3-D: r = c - (deck_xy, deck_z), S3 = blockdiag(D + E,
//     deck_height_sigma_m^2) + P + sigma_r^2 b b' (b the beam's unit vector),
//     sqrt(r' S3^-1 r) <= beam_threshold (1.5);
// with P the MAV's position covariance (estimator), D the deck position's covariance
// (tracker), E = deck_half_size_m^2 / 3 I the deck's extent (a uniform square) and sigma_r the
// lidar's noise. A beam that returned nothing fails the second test.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aerie::landing {

struct SafetyConfig {
  double over_deck_threshold = 1.0;   // [-] Mahalanobis distance, 2-D
  double beam_threshold = 1.5;        // [-] Mahalanobis distance, 3-D
  double deck_half_size_m = 0.75;     // [m] half the deck's side
  double deck_height_sigma_m = 0.05;  // [m] uncertainty of the deck plane's height
  double range_sigma_m = 0.02;        // [m] lidar noise
};

struct SafetyInput {
  Eigen::Vector3d mav_position = Eigen::Vector3d::Zero();        // [m] [enu]
  Eigen::Matrix3d mav_covariance = Eigen::Matrix3d::Zero();      // [m^2]
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> enu
  double range_m = 0;                                            // [m] along body -z
  bool range_valid = false;
  Eigen::Vector2d deck_position = Eigen::Vector2d::Zero();    // [m] [enu]
  Eigen::Matrix2d deck_covariance = Eigen::Matrix2d::Zero();  // [m^2]
  double deck_z_m = 1.5;                                      // [m] [enu z]
};

struct SafetyResult {
  bool over_deck = false;
  bool beam_on_deck = false;
  double over_deck_distance = 0;                      // [-] Mahalanobis
  double beam_distance = 0;                           // [-] Mahalanobis; +inf without a return
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  // [m] [enu] the beam's contact point
  bool safe() const { return over_deck && beam_on_deck; }
};

// The beam's contact point [m] [enu].
Eigen::Vector3d beam_contact(const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude,
                             double range_m);

// @throws std::invalid_argument for a non-positive threshold, size or sigma.
class LidarSafety {
 public:
  explicit LidarSafety(SafetyConfig config = {});
  const SafetyConfig& config() const { return config_; }
  SafetyResult check(const SafetyInput& in) const;

 private:
  SafetyConfig config_;
};

}  // namespace aerie::landing
