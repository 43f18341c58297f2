#include "agent/landing/line_segments.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace aerie::landing {

LineSegmentDetector::LineSegmentDetector(const DetectorConfig& c)
    : ed_(cv::ximgproc::createEdgeDrawing()) {
  auto& p = ed_->params;
  p.EdgeDetectionOperator = cv::ximgproc::EdgeDrawing::PREWITT;
  p.GradientThresholdValue = c.gradient_threshold;
  p.AnchorThresholdValue = c.anchor_threshold;
  p.ScanInterval = 1;
  p.MinPathLength = c.min_line_length_px;
  p.Sigma = static_cast<float>(c.blur_sigma_px);
  p.SumFlag = true;
  p.NFAValidation = true;
  p.MinLineLength = c.min_line_length_px;
  p.LineFitErrorThreshold = c.line_fit_error_px;
}

const std::vector<ImageSegment>& LineSegmentDetector::detect(const cv::Mat& image, cv::Rect roi,
                                                             int level) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw std::invalid_argument("line segments: the image must be 8-bit BGR or grey");
  if (level < 0) throw std::invalid_argument("line segments: negative pyramid level");
  out_.clear();
  roi &= cv::Rect(0, 0, image.cols, image.rows);
  const int scale = 1 << level;
  if (roi.width < 8 * scale || roi.height < 8 * scale) return out_;
  const cv::Mat part = image(roi);
  if (part.channels() == 3)
    cv::cvtColor(part, grey_, cv::COLOR_BGR2GRAY);
  else
    part.copyTo(grey_);
  const cv::Mat* src = &grey_;
  if (level > 0) {
    cv::resize(grey_, small_, cv::Size(roi.width / scale, roi.height / scale), 0, 0,
               cv::INTER_AREA);
    src = &small_;
  }
  ed_->detectEdges(*src);
  ed_->detectLines(lines_);
  out_.reserve(lines_.size());
  // A pixel centre x of the reduced image covers full-image pixels scale x .. scale x + scale - 1.
  const double s = scale, off = (scale - 1) / 2.0;
  for (const cv::Vec4f& l : lines_)
    out_.push_back({{l[0] * s + off + roi.x, l[1] * s + off + roi.y},
                    {l[2] * s + off + roi.x, l[3] * s + off + roi.y}});
  return out_;
}

}  // namespace aerie::landing
