#include "agent/landing/platform_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "agent/landing/deck_plane.hpp"

namespace aerie::landing {
namespace {

// Keeps the best-scoring detection of each detector within `radius` of one another.
void drop_duplicates(std::vector<PlatformDetection>& d, double radius) {
  std::sort(d.begin(), d.end(), [](const PlatformDetection& a, const PlatformDetection& b) {
    return a.score > b.score;
  });
  std::vector<PlatformDetection> kept;
  for (const PlatformDetection& x : d) {
    const bool dup = std::any_of(kept.begin(), kept.end(), [&](const PlatformDetection& k) {
      return k.detector == x.detector && (k.position - x.position).norm() < radius;
    });
    if (!dup) kept.push_back(x);
  }
  d = std::move(kept);
}

}  // namespace

PlatformDetector::PlatformDetector(CameraModel camera, DetectorConfig config)
    : camera_(std::move(camera)), config_(config), lines_(config_) {}

std::vector<PlatformDetection> PlatformDetector::detect(const cv::Mat& image,
                                                        const Eigen::Isometry3d& world_from_camera,
                                                        double deck_z_m, const TrackPrior& prior) {
  const auto& k = camera_.intrinsics();
  if ((image.type() != CV_8UC3 && image.type() != CV_8UC1) || image.cols != k.width ||
      image.rows != k.height)
    throw std::invalid_argument("platform detector: expected an 8-bit " + std::to_string(k.width) +
                                " x " + std::to_string(k.height) + " image");
  const DeckPlane plane(camera_, world_from_camera, deck_z_m);
  trace_ = {};
  std::vector<PlatformDetection> out;
  if (plane.height() <= 0) return out;
  const double half_diag = config_.deck_size_m / std::sqrt(2.0);

  // Where the deck is expected: the prediction, else the deck point under the image centre.
  Eigen::Vector2d centre;
  if (prior.predicted) {
    centre = *prior.predicted;
    const double r = prior.predicted_radius_m + config_.roi_margin_m + half_diag;
    double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
    constexpr int kRim = 16;
    for (int i = 0; i <= kRim; ++i) {
      const double a = 2 * std::numbers::pi * i / kRim;
      const Eigen::Vector2d q =
          i == kRim ? centre : centre + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      const auto px = plane.to_pixel(q, 1e6);
      if (!px) continue;
      u0 = std::min(u0, px->x());
      v0 = std::min(v0, px->y());
      u1 = std::max(u1, px->x());
      v1 = std::max(v1, px->y());
    }
    if (u1 < u0) return out;
    const cv::Rect box(cv::Point(static_cast<int>(std::floor(std::max(u0, -1.0))),
                                 static_cast<int>(std::floor(std::max(v0, -1.0)))),
                       cv::Point(static_cast<int>(std::ceil(std::min(u1, 1e5))) + 1,
                                 static_cast<int>(std::ceil(std::min(v1, 1e5))) + 1));
    trace_.roi = box & cv::Rect(0, 0, k.width, k.height);
  } else {
    const auto c = plane.to_deck(k.cx, k.cy);
    centre = c ? *c : plane.camera_position().head<2>();
    trace_.roi = cv::Rect(0, 0, k.width, k.height);
  }
  if (trace_.roi.empty()) return out;

  // Pyramid level from the deck's size in pixels there.
  double side_px = 0;
  {
    const double h = config_.deck_size_m / 2;
    const auto a = plane.to_pixel(centre + Eigen::Vector2d(-h, 0), 1e6);
    const auto b = plane.to_pixel(centre + Eigen::Vector2d(h, 0), 1e6);
    const auto c = plane.to_pixel(centre + Eigen::Vector2d(0, -h), 1e6);
    const auto d = plane.to_pixel(centre + Eigen::Vector2d(0, h), 1e6);
    if (a && b && c && d) side_px = std::min((*a - *b).norm(), (*c - *d).norm());
  }
  while (trace_.level < config_.max_pyramid_level &&
         side_px / (1 << (trace_.level + 1)) >= config_.pyramid_min_deck_px)
    ++trace_.level;
  trace_.m_per_px =
      side_px > 0 ? config_.deck_size_m / side_px * (1 << trace_.level) : 0.01 * plane.height();

  const auto& segs = lines_.detect(image, trace_.roi, trace_.level);
  trace_.segments =
      merge_collinear(to_deck(segs, plane, 0.5 * trace_.m_per_px), config_, trace_.m_per_px);
  trace_.quads = find_quads(trace_.segments, config_);
  trace_.crosses = find_crosses(trace_.segments, config_, trace_.m_per_px);

  auto accept = [&](DetectorKind kind, const Eigen::Vector2d& xy, double heading, double shape) {
    if (shape < config_.min_score) return;
    const double lp = position_likelihood(xy, prior);
    const double score = shape * lp;
    if (score < config_.min_score) return;
    const auto px = plane.to_pixel(xy, 1e6);
    if (!px) return;
    out.push_back({kind, xy, *px, heading, shape, lp, score});
  };
  for (const Quad& q : trace_.quads)
    accept(DetectorKind::kQuad, q.centre(), q.heading(),
           quad_likelihood(measure_quad(q, config_), config_));
  for (const CrossCandidate& x : trace_.crosses)
    accept(DetectorKind::kCross, x.centre, x.heading, cross_likelihood(x, config_));
  drop_duplicates(out, config_.duplicate_radius_m);
  return out;
}

}  // namespace aerie::landing
