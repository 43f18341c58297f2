// Line segments of a camera image with EDLines (OpenCV contrib's cv::ximgproc::EdgeDrawing): the
// grey image of a region of interest, reduced by 2^level (INTER_AREA), edge drawing and line
// fitting, the segments' ends back in full-image pixels. Not thread-safe (EdgeDrawing keeps its
// buffers): one detector per thread.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/ximgproc/edge_drawing.hpp>
#include <vector>

#include "agent/landing/detector_config.hpp"

namespace aerie::landing {

struct ImageSegment {
  Eigen::Vector2d a, b;  // [px] ends in the full image
};

class LineSegmentDetector {
 public:
  explicit LineSegmentDetector(const DetectorConfig& config);

  // Segments inside `roi` (clipped to the image) of `image` (CV_8UC3 BGR or CV_8UC1 grey) at
  // pyramid level `level` (0: full resolution). An empty region gives no segments.
  // @throws std::invalid_argument for another image type or a negative level.
  const std::vector<ImageSegment>& detect(const cv::Mat& image, cv::Rect roi, int level);

 private:
  cv::Ptr<cv::ximgproc::EdgeDrawing> ed_;
  cv::Mat grey_, small_;
  std::vector<cv::Vec4f> lines_;
  std::vector<ImageSegment> out_;
};

}  // namespace aerie::landing
