// Challenge 1 fisheye frames rendered by the simulator's camera with their ground truth, for the
// detector tests: one platform on the ground texture, a camera at a chosen pose over it, and the
// degradations the renderer does not model (motion blur along a direction, sensor noise, a
// contrast and brightness change, gamma).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>

#include "aerie_msgs/body_state_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"

namespace aerie::landing::test {

struct Shot {
  double height_m = 5;                               // camera over the deck plane
  Eigen::Vector2d deck = Eigen::Vector2d(3, -2);     // [m] [enu] deck centre
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // [m] camera from the deck centre
  double deck_heading = 0.3;                         // [rad]
  double roll = 0, pitch = 0, yaw = 0;               // [rad] MAV attitude
  double t_s = 0;                                    // lighting phase
  double blur_px = 0, blur_angle = 0;                // motion blur length and direction
  double noise_std = 0;                              // [grey levels]
  double contrast = 1, brightness = 0, gamma = 1;
  bool platform = true;
};

constexpr double kDeckHeight = 1.5;

struct Rendered {
  cv::Mat image;
  Eigen::Isometry3d world_from_camera;
  std::optional<Eigen::Vector2d> truth_pixel;  // deck centre, when in view
};

inline Rendered render(const hal::CameraRenderer& cam, const Shot& s, std::uint64_t seed = 1) {
  Rendered r;
  hal::CameraScene scene;
  if (s.platform) {
    hal::SceneBody b;
    b.kind = aerie_msgs::body_state_t::KIND_PLATFORM;
    b.position = Eigen::Vector3d(s.deck.x(), s.deck.y(), kDeckHeight);
    b.heading = s.deck_heading;
    b.size_m = 1.5;
    scene.bodies.push_back(b);
  }
  const Eigen::Quaterniond q(Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(s.pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(s.roll, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d p(s.deck.x() + s.offset.x(), s.deck.y() + s.offset.y(),
                          kDeckHeight + s.height_m);
  r.world_from_camera = hal::nadir_camera_pose(p, q);
  cam.render(scene, r.world_from_camera, s.t_s, r.image);
  cv::Point2d px;
  const Eigen::Vector3d c(s.deck.x(), s.deck.y(), kDeckHeight);
  if (s.platform && cam.project(r.world_from_camera.inverse() * c, px) && px.x >= 0 && px.y >= 0 &&
      px.x <= r.image.cols - 1 && px.y <= r.image.rows - 1)
    r.truth_pixel = Eigen::Vector2d(px.x, px.y);
  if (s.blur_px >= 1) {
    const int n = static_cast<int>(std::ceil(s.blur_px)) | 1;
    cv::Mat k = cv::Mat::zeros(n, n, CV_32F);
    const double c0 = (n - 1) / 2.0;
    cv::line(k, cv::Point2d(c0 - c0 * std::cos(s.blur_angle), c0 - c0 * std::sin(s.blur_angle)),
             cv::Point2d(c0 + c0 * std::cos(s.blur_angle), c0 + c0 * std::sin(s.blur_angle)),
             cv::Scalar(1), 1, cv::LINE_AA);
    k /= cv::sum(k)[0];
    cv::filter2D(r.image, r.image, -1, k);
  }
  if (s.contrast != 1 || s.brightness != 0 || s.gamma != 1) {
    cv::Mat lut(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i)
      lut.at<std::uint8_t>(i) = cv::saturate_cast<std::uint8_t>(
          255 * std::pow(std::clamp((i * s.contrast + s.brightness) / 255.0, 0.0, 1.0), s.gamma));
    cv::LUT(r.image, lut, r.image);
  }
  if (s.noise_std > 0) {
    cv::Mat n(r.image.size(), CV_16SC3);
    cv::RNG rng(seed);
    rng.fill(n, cv::RNG::NORMAL, 0, s.noise_std);
    cv::Mat f;
    r.image.convertTo(f, CV_16SC3);
    f += n;
    f.convertTo(r.image, CV_8UC3);
  }
  return r;
}

}  // namespace aerie::landing::test
