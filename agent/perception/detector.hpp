// The colour-blob object detector of Challenge 3 (paper: "Object Detection, Tracking, and
// Servoing"): colour classes by boxes in CIE L*a*b* (through ColourTable), morphological
// smoothing, external contours, shape features, and the classification into small disc, large
// object or outlier, with the expected sizes from the altitude gating what is too small or too
// big. Candidate points are undistorted, never the frame.
//
// Two stages keep it cheap: a coarse search classifies one pixel in coarse_step_px x
// coarse_step_px and finds connected groups of coloured samples; only a window around each group
// is then classified at the detection resolution, smoothed and measured. An object therefore
// needs about coarse_min_samples coarse samples inside it to be found: at the default 4 px step,
// a disc of 10 px diameter at full resolution (20 px at quarter).
//
// Resolution: kFull uses every pixel of the input frame; kQuarter every second pixel of every
// second row (a quarter of the pixels; what servoing uses). Pixel coordinates in the results are
// always those of the full input frame.
//
// Thread safety: detect() is const and keeps no state; one Detector may serve several threads.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "agent/hal/hal.hpp"
#include "agent/perception/colour_table.hpp"
#include "agent/perception/perception_params.hpp"
#include "agent/perception/shape.hpp"

namespace aerie::perception {

AERIE_ENUM(Resolution, std::int8_t, kFull, kQuarter);

struct Detection {
  Colour colour = Colour::kUnknown;
  ObjectClass object_class = ObjectClass::kOutlier;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // [px] region centroid, distorted input
  // Two points of the object a known distance apart, for the inverse projection: the ends of a
  // disc's diameter along its major axis, or the two sides of a large object across its width.
  Eigen::Vector2d end1_px = Eigen::Vector2d::Zero(), end2_px = Eigen::Vector2d::Zero();  // [px]
  std::optional<Eigen::Vector2d> end1_n, end2_n;  // undistorted normalised coordinates of them
  double known_distance_m = 0;     // [m] between the two points (disc diameter or large width)
  double size_ratio = 0;           // [-] measured / expected size at the altitude (0 for outliers)
  ShapeFeatures shape;             // in pixels of the resolution detected at
  std::vector<cv::Point> contour;  // [px] in the full input frame
};

class Detector {
 public:
  // @throws std::invalid_argument for intrinsics without a size or a focal length.
  Detector(const PerceptionConfig& config, const hal::CameraIntrinsics& intrinsics);

  // Every blob of an object colour that passes the size gates, classified (outliers included:
  // keep those with object_class != kOutlier for objects).
  // `bgr`: CV_8UC3 of the intrinsics' width x height. `altitude_m`: distance from the camera to
  // the ground plane along the optical axis [m] (the height for a nadir camera), > 0.
  // @throws std::invalid_argument for an image of another size or type, or altitude_m <= 0.
  std::vector<Detection> detect(const cv::Mat& bgr, double altitude_m,
                                Resolution resolution = Resolution::kFull) const;

  const PerceptionConfig& config() const { return config_; }
  const hal::CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const ColourTable& colours() const { return table_; }

 private:
  void measure(Detection& d, double altitude_m, int stride) const;

  PerceptionConfig config_;
  hal::CameraIntrinsics intrinsics_;
  ColourTable table_;
};

}  // namespace aerie::perception
