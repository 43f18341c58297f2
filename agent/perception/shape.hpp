// Shape features of one blob and the classification into small disc, large object or outlier
// (paper: "Object Detection, Tracking, and Servoing"). Features are computed from the external
// contour (pixel centres of the boundary, as cv::findContours gives them) and from the region it
// encloses, in the pixels of the image the contour was found in.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "agent/perception/perception_params.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::perception {

AERIE_ENUM(ObjectClass, std::int8_t, kSmall, kLarge, kOutlier);

struct ShapeFeatures {
  double area_px = 0;           // [px^2] pixels of the region
  cv::Point2d centroid;         // [px] of the region
  double length_px = 0;         // [px] long side of the minimum-area rectangle of the region
  double width_px = 0;          // [px] short side
  double convexity = 0;         // [-] convex hull perimeter / contour perimeter (1: convex)
  double solidity = 0;          // [-] region area / convex hull area (1: convex)
  double ellipse_variance = 0;  // [-] std / mean of the contour points' Mahalanobis radius under
                                // the region's inertia ellipse (0: an exact ellipse)
  // The region's second central moments [px^2] (each pixel counted as a unit square) and what
  // follows from them: the inertia ellipse's axes and eccentricity sqrt(1 - minor^2 / major^2).
  cv::Matx22d covariance = cv::Matx22d::zeros();
  cv::Point2d major_axis;     // unit vector along the inertia ellipse's major axis
  double variance_major = 0;  // [px^2] along major_axis
  double variance_minor = 0;  // [px^2] along the minor axis
  double eccentricity = 0;    // [-]
};

// Features of the region enclosed by `contour` (at least 3 points; a degenerate contour gives
// zeros, which classify() rejects).
ShapeFeatures shape_features(const std::vector<cv::Point>& contour);

// The features with the inertia ellipse mapped by the linear map `j` (covariance j C j^T, and
// its axes, variances and eccentricity); the others unchanged. The detector maps a blob through
// the lens's local undistortion, so that shapes are judged as a pinhole camera would see them
// (ellipse variance, solidity are invariant under such a map).
ShapeFeatures mapped(const ShapeFeatures& f, const cv::Matx22d& j);

// Classifies by the thresholds and the expected sizes [px] (from the altitude: the small disc's
// diameter, the large object's width and length, in the pixels of the features).
//   small:   ellipse variance, eccentricity, solidity and convexity within their limits and the
//            diameter (4 sqrt(variance_major), exact for a uniform disc) within size_ratio of
//            the expected one;
//   large:   elongation sqrt(variance_major / variance_minor) (length / width for a uniform bar)
//            at least its minimum, solidity at least its minimum, the width sqrt(12
//            variance_minor) within width_ratio of the expected one and the length sqrt(12
//            variance_major) at most max_length_ratio times the expected one;
//   outlier: anything else.
ObjectClass classify(const ShapeFeatures& f, const ShapeThresholds& t, double disc_diameter_px,
                     double large_width_px, double large_length_px);

}  // namespace aerie::perception
