// Outlier rejection of the platform detectors (paper "Outlier Rejection"). Candidates are already
// on the deck plane, so their true sizes are measured and compared with the platform's:
//   quad:  diagonals d1, d2 -> ratio r = min/max(d1, d2) (nominal 1) and scale
//          c = (d1 + d2) / (2 t), t = sqrt(2) deck side (nominal 1); also the ratio of the
//          shortest to the longest side (nominal 1: equal diagonals alone allow any rectangle);
//   cross: the bar's widths w1, w2 (nominal bar width) and the crossing square's diagonals
//          c1, c2 (nominal sqrt(2) bar width);
// each through a Gaussian likelihood L(y, mu, sigma) = exp(-(y - mu)^2 / (2 sigma^2)), times the
// position likelihood of the track prior. A threshold on the product (DetectorConfig::min_score)
// decides. Reprojections of what is not flat on the deck plane are distorted and fail.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "agent/landing/cross_detector.hpp"
#include "agent/landing/detector_config.hpp"
#include "agent/landing/quad_detector.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {

// exp(-(y - mu)^2 / (2 sigma^2)), in (0, 1]. @pre sigma > 0.
double gaussian_likelihood(double y, double mu, double sigma);

// What the track tells about where a detection may be: across the road a truncated Gaussian
// (the platform keeps near the centre line and never leaves the road), and, once the tracker has
// converged, near its prediction.
struct TrackPrior {
  const Track* track = nullptr;              // none: every position is equally likely
  double across_sigma_m = 1.0;               // [m] lateral offset's standard deviation
  double across_limit_m = 2.5;               // [m] offsets beyond this are impossible
  std::optional<Eigen::Vector2d> predicted;  // [m] [enu] the tracker's deck position, if any
  double predicted_radius_m = 2;             // [m] its uncertainty (the Gaussian's sigma)
};

// Position likelihood in [0, 1] of a deck centre at `xy` [m] [enu] (1 without a track).
double position_likelihood(const Eigen::Vector2d& xy, const TrackPrior& prior);

struct QuadMeasures {
  double diagonal_ratio = 0, side_ratio = 0, scale = 0;  // [-]
};
QuadMeasures measure_quad(const Quad& quad, const DetectorConfig& config);
// l_r * l_side * l_c of the quad's measures.
double quad_likelihood(const QuadMeasures& m, const DetectorConfig& config);
// l_w1 * l_w2 * l_c1 * l_c2 of the bar's measures.
double cross_likelihood(const CrossCandidate& cross, const DetectorConfig& config);

}  // namespace aerie::landing
