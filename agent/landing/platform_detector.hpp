// The Challenge 1 platform detector on one camera frame (paper "Platform Detection"): EDLines
// segments in a region of interest at a pyramid level, reprojected onto the deck plane, merged,
// the quadrilateral and the cross detector in parallel on the same segments, outlier rejection
// (shape likelihoods times the track prior's position likelihood), one detection per detector
// and place.
//
//   region of interest: with a prediction in the prior, the image box of the circle of radius
//     predicted_radius_m + roi_margin_m + half the deck's diagonal round it; otherwise the frame;
//   pyramid level: halve while the deck would still span pyramid_min_deck_px there.
//
// Not thread-safe (the segment detector keeps buffers): one detector per thread.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "agent/landing/camera_model.hpp"
#include "agent/landing/cross_detector.hpp"
#include "agent/landing/deck_segments.hpp"
#include "agent/landing/detector_config.hpp"
#include "agent/landing/line_segments.hpp"
#include "agent/landing/outlier_rejection.hpp"
#include "agent/landing/quad_detector.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::landing {

AERIE_ENUM(DetectorKind, std::int8_t, kQuad, kCross);

struct PlatformDetection {
  DetectorKind detector = DetectorKind::kQuad;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // [m] [enu x, y] deck centre
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();     // [px] deck centre in the image
  double heading = 0;              // [rad] deck (quad: mod pi/2) or bar (cross: mod pi) direction
  double shape_likelihood = 0;     // [-] ratio and scale, or widths and diagonals
  double position_likelihood = 1;  // [-] track prior
  double score = 0;                // [-] their product, >= DetectorConfig::min_score
};

// What one frame went through, for drawing and tests.
struct DetectorTrace {
  cv::Rect roi;
  int level = 0;
  double m_per_px = 0;                // [m] a pixel's deck footprint at that level
  std::vector<DeckSegment> segments;  // merged, on the deck plane
  std::vector<Quad> quads;
  std::vector<CrossCandidate> crosses;
};

class PlatformDetector {
 public:
  PlatformDetector(CameraModel camera, DetectorConfig config);

  const CameraModel& camera() const { return camera_; }
  const DetectorConfig& config() const { return config_; }

  // Detections in `image` (CV_8UC3 BGR or CV_8UC1, the camera's size), best score first.
  // `world_from_camera`: OpenCV camera frame -> enu at the exposure; `deck_z_m` [m] [enu]: the
  // deck plane. @throws std::invalid_argument for an image of another type or size.
  std::vector<PlatformDetection> detect(const cv::Mat& image,
                                        const Eigen::Isometry3d& world_from_camera, double deck_z_m,
                                        const TrackPrior& prior = {});
  // The last detect()'s intermediate results.
  const DetectorTrace& trace() const { return trace_; }

 private:
  CameraModel camera_;
  DetectorConfig config_;
  LineSegmentDetector lines_;
  DetectorTrace trace_;
};

}  // namespace aerie::landing
