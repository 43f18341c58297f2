#include "agent/perception/detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "agent/perception/inverse_projection.hpp"

namespace aerie::perception {
namespace {

// Unions overlapping rectangles until none overlap.
void merge_overlapping(std::vector<cv::Rect>& rects) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < rects.size(); ++j) {
        if ((rects[i] & rects[j]).area() > 0) {
          rects[i] |= rects[j];
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
  }
}

// Jacobian of the undistortion at the distorted pixel (u, v): pinhole pixels (fx, fy scaled
// normalised coordinates) per distorted pixel. Empty where the model does not invert.
std::optional<cv::Matx22d> undistortion_jacobian(const hal::CameraIntrinsics& k, double u,
                                                 double v) {
  constexpr double kStep = 0.5;  // [px]
  const auto xm = undistort_point(k, u - kStep, v), xp = undistort_point(k, u + kStep, v);
  const auto ym = undistort_point(k, u, v - kStep), yp = undistort_point(k, u, v + kStep);
  if (!xm || !xp || !ym || !yp) return std::nullopt;
  const Eigen::Vector2d du = (*xp - *xm) / (2 * kStep), dv = (*yp - *ym) / (2 * kStep);
  return cv::Matx22d(k.fx * du.x(), k.fx * dv.x(), k.fy * du.y(), k.fy * dv.y());
}

}  // namespace

Detector::Detector(const PerceptionConfig& config, const hal::CameraIntrinsics& intrinsics)
    : config_(config), intrinsics_(intrinsics), table_(config) {
  if (intrinsics.width < 2 || intrinsics.height < 2 || !(intrinsics.fx > 0) || !(intrinsics.fy > 0))
    throw std::invalid_argument("detector: camera intrinsics need a size and focal lengths");
}

std::vector<Detection> Detector::detect(const cv::Mat& bgr, double altitude_m,
                                        Resolution resolution) const {
  if (bgr.type() != CV_8UC3 || bgr.cols != intrinsics_.width || bgr.rows != intrinsics_.height)
    throw std::invalid_argument("detector: expected a " + std::to_string(intrinsics_.width) +
                                " x " + std::to_string(intrinsics_.height) + " BGR image, got " +
                                std::to_string(bgr.cols) + " x " + std::to_string(bgr.rows) +
                                " of type " + std::to_string(bgr.type()));
  if (!(altitude_m > 0)) throw std::invalid_argument("detector: altitude must be positive");
  const int stride = resolution == Resolution::kFull ? 1 : 2;
  const int step = std::max(1, config_.coarse_step_px) * stride;  // [px] of the input frame
  const std::uint8_t* lut = table_.data();
  auto cls = [lut](const std::uint8_t* p) { return lut[ColourTable::index(p[0], p[1], p[2])]; };

  // Coarse search: one sample per step x step cell, at its centre.
  const int cw = bgr.cols / step, ch = bgr.rows / step;
  thread_local cv::Mat coarse;
  coarse.create(ch, cw, CV_8U);
  for (int j = 0; j < ch; ++j) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(j * step + step / 2) + 3 * (step / 2);
    std::uint8_t* out = coarse.ptr<std::uint8_t>(j);
    for (int i = 0; i < cw; ++i) out[i] = cls(row + 3 * step * i);
  }
  thread_local cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(coarse, labels, stats, centroids, 8, CV_32S);

  // Expected sizes [px of the input frame] at the image centre.
  const double disc_px = intrinsics_.fx * config_.small_diameter_m / altitude_m;
  const double large_px = intrinsics_.fx * config_.large_length_m / altitude_m;
  const double too_big_px = std::max(disc_px, large_px) * 1.5 + 2.0 * step;
  const int margin = 2 * step + config_.morphology_px;

  std::vector<cv::Rect> windows;
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  for (int l = 1; l < n; ++l) {
    const int* s = stats.ptr<int>(l);
    if (s[cv::CC_STAT_AREA] < config_.coarse_min_samples) continue;
    const int w = s[cv::CC_STAT_WIDTH] * step, h = s[cv::CC_STAT_HEIGHT] * step;
    if (w > too_big_px && h > too_big_px) continue;  // bigger than anything at this altitude
    const cv::Rect r(s[cv::CC_STAT_LEFT] * step - margin, s[cv::CC_STAT_TOP] * step - margin,
                     w + 2 * margin, h + 2 * margin);
    windows.push_back(r & frame);
  }
  merge_overlapping(windows);

  // Fine stage: each window classified at the detection resolution, per colour smoothed and
  // traced.
  std::vector<Detection> out;
  const int side = std::max(3, (config_.morphology_px / stride) | 1);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side));
  // Specks far below a disc's area (a disc at the image corner of a strongly distorted lens keeps
  // about 40 % of it) are dropped before measuring; classify() judges the rest.
  const double min_area = 0.05 * disc_px * disc_px / (stride * stride);
  thread_local cv::Mat window, mask;
  std::vector<std::vector<cv::Point>> contours;
  for (const cv::Rect& r : windows) {
    const int ww = (r.width + stride - 1) / stride, wh = (r.height + stride - 1) / stride;
    window.create(wh, ww, CV_8U);
    unsigned present = 0;
    for (int j = 0; j < wh; ++j) {
      const std::uint8_t* row = bgr.ptr<std::uint8_t>(r.y + j * stride) + 3 * r.x;
      std::uint8_t* o = window.ptr<std::uint8_t>(j);
      for (int i = 0; i < ww; ++i) {
        o[i] = cls(row + 3 * stride * i);
        present |= 1U << o[i];
      }
    }
    for (int c = 1; c <= kColourCount; ++c) {
      if (!(present & (1U << c))) continue;
      cv::compare(window, cv::Scalar(c), mask, cv::CMP_EQ);
      cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
      cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
      contours.clear();
      cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      for (auto& contour : contours) {
        if (cv::contourArea(contour) < min_area) continue;  // too small for this altitude
        Detection d;
        d.colour = static_cast<Colour>(c);
        d.shape = shape_features(contour);
        if (d.shape.area_px < min_area) continue;
        const cv::Rect box = cv::boundingRect(contour);
        const bool at_edge = (r.x + box.x * stride <= 0) || (r.y + box.y * stride <= 0) ||
                             (r.x + (box.x + box.width) * stride >= bgr.cols - 1) ||
                             (r.y + (box.y + box.height) * stride >= bgr.rows - 1);
        for (cv::Point& p : contour) p = {r.x + p.x * stride, r.y + p.y * stride};
        d.contour = std::move(contour);
        d.centre_px = {r.x + stride * d.shape.centroid.x, r.y + stride * d.shape.centroid.y};
        measure(d, altitude_m, stride);
        // A disc cut by the image border has a biased centre and size.
        if (d.object_class == ObjectClass::kSmall && at_edge)
          d.object_class = ObjectClass::kOutlier;
        out.push_back(std::move(d));
      }
    }
  }
  return out;
}

void Detector::measure(Detection& d, double altitude_m, int stride) const {
  const auto& k = intrinsics_;
  const auto centre_n = undistort_point(k, d.centre_px.x(), d.centre_px.y());
  const auto jac = undistortion_jacobian(k, d.centre_px.x(), d.centre_px.y());
  if (!centre_n || !jac) {
    d.object_class = ObjectClass::kOutlier;
    return;
  }
  // The blob as a pinhole camera of the same focal length would see it: inertia ellipse in full
  // resolution pixels, mapped through the local undistortion.
  const ShapeFeatures f = mapped(d.shape, *jac * static_cast<double>(stride));
  const double scale = k.fx / altitude_m;  // [px/m] expected at the image centre
  d.object_class = classify(f, config_.shape, config_.small_diameter_m * scale,
                            config_.large_width_m * scale, config_.large_length_m * scale);
  // The two points a known distance apart, in pinhole pixels about the centre.
  const Eigen::Vector2d major(f.major_axis.x, f.major_axis.y), minor(-major.y(), major.x());
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  if (d.object_class == ObjectClass::kSmall) {
    offset = 2 * std::sqrt(f.variance_major) * major;  // radius of a uniform disc
    d.known_distance_m = config_.small_diameter_m;
    d.size_ratio = 4 * std::sqrt(f.variance_major) / (config_.small_diameter_m * scale);
  } else if (d.object_class == ObjectClass::kLarge) {
    offset = std::sqrt(3 * f.variance_minor) * minor;  // half width of a uniform bar
    d.known_distance_m = config_.large_width_m;
    d.size_ratio = std::sqrt(12 * f.variance_minor) / (config_.large_width_m * scale);
  } else {
    d.end1_px = d.end2_px = d.centre_px;
    return;
  }
  const Eigen::Vector2d offset_n(offset.x() / k.fx, offset.y() / k.fy);
  d.end1_n = *centre_n - offset_n;
  d.end2_n = *centre_n + offset_n;
  const auto e1 = project_point(k, {d.end1_n->x(), d.end1_n->y(), 1});
  const auto e2 = project_point(k, {d.end2_n->x(), d.end2_n->y(), 1});
  d.end1_px = e1.value_or(d.centre_px);
  d.end2_px = e2.value_or(d.centre_px);
}

}  // namespace aerie::perception
