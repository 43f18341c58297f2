#include "agent/landing/outlier_rejection.hpp"

#include <algorithm>
#include <cmath>

namespace aerie::landing {

double gaussian_likelihood(double y, double mu, double sigma) {
  const double z = (y - mu) / sigma;
  return std::exp(-0.5 * z * z);
}

double position_likelihood(const Eigen::Vector2d& xy, const TrackPrior& p) {
  double l = 1;
  if (p.track != nullptr) {
    const auto n = p.track->nearest(xy);
    if (!n || std::abs(n->offset) > p.across_limit_m) return 0;
    l *= gaussian_likelihood(n->offset, 0, p.across_sigma_m);
  }
  if (p.predicted) l *= gaussian_likelihood((xy - *p.predicted).norm(), 0, p.predicted_radius_m);
  return l;
}

QuadMeasures measure_quad(const Quad& q, const DetectorConfig& c) {
  QuadMeasures m;
  const double d1 = (q.corners[2] - q.corners[0]).norm();
  const double d2 = (q.corners[3] - q.corners[1]).norm();
  m.diagonal_ratio = std::max(d1, d2) > 0 ? std::min(d1, d2) / std::max(d1, d2) : 0;
  m.scale = (d1 + d2) / (2 * std::sqrt(2.0) * c.deck_size_m);
  double lo = 1e18, hi = 0;
  for (int k = 0; k < 4; ++k) {
    const double s = (q.corners[(k + 1) % 4] - q.corners[k]).norm();
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  m.side_ratio = hi > 0 ? lo / hi : 0;
  return m;
}

double quad_likelihood(const QuadMeasures& m, const DetectorConfig& c) {
  return gaussian_likelihood(m.diagonal_ratio, 1, c.sigma_ratio) *
         gaussian_likelihood(m.side_ratio, 1, c.sigma_ratio) *
         gaussian_likelihood(m.scale, 1, c.sigma_scale);
}

double cross_likelihood(const CrossCandidate& x, const DetectorConfig& c) {
  const double diag = std::sqrt(2.0) * c.bar_width_m;
  return gaussian_likelihood(x.w1, c.bar_width_m, c.sigma_width_m) *
         gaussian_likelihood(x.w2, c.bar_width_m, c.sigma_width_m) *
         gaussian_likelihood(x.c1, diag, c.sigma_diag_m) *
         gaussian_likelihood(x.c2, diag, c.sigma_diag_m);
}

}  // namespace aerie::landing
