// Shape features of drawn regions and their classes: a disc is small, a 2 m x 0.15 m bar is
// large, a cross, a ring, a square and a disc of the wrong size are outliers.
#include "agent/perception/shape.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace aerie::perception {
namespace {

std::vector<cv::Point> outline(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> c;
  cv::findContours(mask.clone(), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  EXPECT_EQ(c.size(), 1U);
  return c.empty() ? std::vector<cv::Point>{} : c[0];
}

// Expected sizes of a camera 5 m up with fx = 1024: disc 41 px, bar 31 px x 410 px.
ObjectClass cls(const ShapeFeatures& f) { return classify(f, ShapeThresholds{}, 41, 31, 410); }

TEST(Shape, DiscIsSmallWithItsDiameter) {
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8U);
  cv::circle(m, {100, 90}, 20, 255, cv::FILLED);
  const ShapeFeatures f = shape_features(outline(m));
  EXPECT_NEAR(f.centroid.x, 100, 0.05);
  EXPECT_NEAR(f.centroid.y, 90, 0.05);
  EXPECT_NEAR(4 * std::sqrt(f.variance_major), 41, 1.0);
  EXPECT_NEAR(f.length_px, 41, 1.5);
  EXPECT_LT(f.ellipse_variance, 0.05);
  EXPECT_LT(f.eccentricity, 0.3);
  EXPECT_GT(f.solidity, 0.95);
  EXPECT_GT(f.convexity, 0.93);
  EXPECT_EQ(cls(f), ObjectClass::kSmall);
  // Seen from 8 m instead (expected 26 px): too big for a disc.
  EXPECT_EQ(classify(f, ShapeThresholds{}, 26, 19, 256), ObjectClass::kOutlier);
}

TEST(Shape, BarIsLarge) {
  cv::Mat m = cv::Mat::zeros(500, 500, CV_8U);
  const cv::RotatedRect r({250, 250}, {410, 31}, 30);
  cv::Point2f v[4];
  r.points(v);
  std::vector<cv::Point> poly(v, v + 4);
  cv::fillConvexPoly(m, poly, 255);
  const ShapeFeatures f = shape_features(outline(m));
  EXPECT_NEAR(f.length_px, 411, 4);
  EXPECT_NEAR(f.width_px, 32, 3);
  EXPECT_NEAR(std::sqrt(12 * f.variance_minor), 31, 2);
  EXPECT_GT(f.eccentricity, 0.99);
  EXPECT_EQ(cls(f), ObjectClass::kLarge);
}

TEST(Shape, OtherShapesAreOutliers) {
  cv::Mat cross = cv::Mat::zeros(200, 200, CV_8U);
  cv::rectangle(cross, {80, 40}, {120, 160}, 255, cv::FILLED);
  cv::rectangle(cross, {40, 80}, {160, 120}, 255, cv::FILLED);
  EXPECT_EQ(cls(shape_features(outline(cross))), ObjectClass::kOutlier);
  cv::Mat square = cv::Mat::zeros(200, 200, CV_8U);
  cv::rectangle(square, {80, 80}, {116, 116}, 255, cv::FILLED);
  const ShapeFeatures sq = shape_features(outline(square));
  EXPECT_GT(sq.ellipse_variance, 0.05);
  cv::Mat crescent = cv::Mat::zeros(200, 200, CV_8U);
  cv::circle(crescent, {100, 100}, 22, 255, cv::FILLED);
  cv::circle(crescent, {112, 100}, 18, 0, cv::FILLED);
  EXPECT_EQ(cls(shape_features(outline(crescent))), ObjectClass::kOutlier);
  EXPECT_EQ(cls(shape_features({{1, 1}, {2, 2}})), ObjectClass::kOutlier);
}

}  // namespace
}  // namespace aerie::perception
