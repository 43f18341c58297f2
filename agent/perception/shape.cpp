#include "agent/perception/shape.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace aerie::perception {
namespace {

void set_inertia(ShapeFeatures& f, const cv::Matx22d& c) {
  f.covariance = c;
  const double cxx = c(0, 0), cyy = c(1, 1), cxy = c(0, 1);
  const double mean = (cxx + cyy) / 2, diff = (cxx - cyy) / 2;
  const double root = std::sqrt(diff * diff + cxy * cxy);
  f.variance_major = mean + root;
  f.variance_minor = std::max(1e-9, mean - root);
  const double angle = 0.5 * std::atan2(2 * cxy, cxx - cyy);
  f.major_axis = {std::cos(angle), std::sin(angle)};
  f.eccentricity =
      f.variance_major > 0 ? std::sqrt(std::max(0.0, 1 - f.variance_minor / f.variance_major)) : 0;
}

}  // namespace

ShapeFeatures mapped(const ShapeFeatures& f, const cv::Matx22d& j) {
  ShapeFeatures out = f;
  set_inertia(out, j * f.covariance * j.t());
  return out;
}

ShapeFeatures shape_features(const std::vector<cv::Point>& contour) {
  ShapeFeatures f;
  if (contour.size() < 3) return f;
  // Region moments: the contour filled into its bounding box.
  const cv::Rect box = cv::boundingRect(contour);
  cv::Mat mask = cv::Mat::zeros(box.height, box.width, CV_8U);
  const std::vector<std::vector<cv::Point>> one{contour};
  cv::drawContours(mask, one, 0, cv::Scalar(1), cv::FILLED, cv::LINE_8, cv::noArray(), 0,
                   -box.tl());
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 < 1) return f;
  f.area_px = m.m00;
  f.centroid = {box.x + m.m10 / m.m00, box.y + m.m01 / m.m00};
  const double cxx = m.mu20 / m.m00, cyy = m.mu02 / m.m00, cxy = m.mu11 / m.m00;
  // A pixel is a unit square: its own variance 1/12 in each direction.
  set_inertia(f, cv::Matx22d(cxx + 1.0 / 12, cxy, cxy, cyy + 1.0 / 12));

  // The minimum-area rectangle through boundary pixel centres is one pixel short in each side.
  const cv::RotatedRect rect = cv::minAreaRect(contour);
  f.length_px = std::max(rect.size.width, rect.size.height) + 1;
  f.width_px = std::min(rect.size.width, rect.size.height) + 1;

  std::vector<cv::Point> hull;
  cv::convexHull(contour, hull);
  const double perimeter = cv::arcLength(contour, true);
  const double hull_perimeter = cv::arcLength(hull, true);
  f.convexity = perimeter > 0 ? std::min(1.0, hull_perimeter / perimeter) : 0;
  // Hull area through boundary pixel centres, grown by half a pixel all round (as the region).
  const double hull_area = cv::contourArea(hull) + hull_perimeter / 2 + 1;
  f.solidity = hull_area > 0 ? std::min(1.0, f.area_px / hull_area) : 0;

  // Ellipse variance: Mahalanobis radius of each contour point under the region covariance.
  const double det = cxx * cyy - cxy * cxy;
  if (det > 1e-9) {
    const double ixx = cyy / det, iyy = cxx / det, ixy = -cxy / det;
    double sum = 0, sum2 = 0;
    for (const cv::Point& p : contour) {
      const double dx = p.x - f.centroid.x, dy = p.y - f.centroid.y;
      const double d = std::sqrt(std::max(0.0, dx * dx * ixx + 2 * dx * dy * ixy + dy * dy * iyy));
      sum += d;
      sum2 += d * d;
    }
    const double n = static_cast<double>(contour.size());
    const double mu = sum / n;
    const double var = std::max(0.0, sum2 / n - mu * mu);
    f.ellipse_variance = mu > 0 ? std::sqrt(var) / mu : 1;
  } else {
    f.ellipse_variance = 1;
  }
  return f;
}

ObjectClass classify(const ShapeFeatures& f, const ShapeThresholds& t, double disc_diameter_px,
                     double large_width_px, double large_length_px) {
  if (f.area_px <= 0) return ObjectClass::kOutlier;
  const double diameter = 4 * std::sqrt(f.variance_major);
  if (f.ellipse_variance <= t.disc_max_ellipse_variance &&
      f.eccentricity <= t.disc_max_eccentricity && f.solidity >= t.disc_min_solidity &&
      f.convexity >= t.disc_min_convexity && disc_diameter_px > 0 &&
      t.disc_size_ratio.contains(diameter / disc_diameter_px))
    return ObjectClass::kSmall;
  const double width = std::sqrt(12 * f.variance_minor);
  const double length = std::sqrt(12 * f.variance_major);
  if (length >= t.large_min_elongation * width && f.solidity >= t.large_min_solidity &&
      large_width_px > 0 && t.large_width_ratio.contains(width / large_width_px) &&
      length <= t.large_max_length_ratio * large_length_px)
    return ObjectClass::kLarge;
  return ObjectClass::kOutlier;
}

}  // namespace aerie::perception
