// Test frames with ground truth for the detector: seeded random Challenge 3 scenes (small discs
// of the four disc colours, orange large objects, the drop box) under the simulator's nadir
// camera at a given altitude and tilt, and the ways a frame can differ from the renderer's
// defaults (another ground, blur, noise, exposure, colour cast). Header-only, tests only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"

namespace aerie::perception::testing {

using B = aerie_msgs::body_state_t;

struct TruthDisc {
  std::int8_t colour = 0;
  Eigen::Vector3d enu = Eigen::Vector3d::Zero();     // [m] top face centre
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();  // [m] [camera]
  cv::Point2d pixel;                                 // projected centre
  bool fully_visible = false;  // the whole disc inside the image, 3 px from the border
};

struct RenderedScene {
  cv::Mat bgr;
  hal::CameraScene scene;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  std::vector<TruthDisc> discs;
  double altitude_m = 0;  // [m] along the optical axis to the ground plane
};

// Options of a random scene.
struct SceneSpec {
  double height_m = 5;        // [m] camera over the ground
  double max_tilt_rad = 0.1;  // each of roll and pitch uniform in +-max_tilt
  int discs = 8;
  int large = 1;
  bool dropbox = true;
  double disc_diameter_m = 0.2;
};

// Ground-plane point (z = 0) seen at pixel (u, v), by inverting the renderer's projection
// numerically (a few Newton steps on the pinhole guess).
inline Eigen::Vector3d ground_at(const hal::CameraRenderer& cam, const Eigen::Isometry3d& wfc,
                                 double u, double v) {
  const auto& k = cam.config().intrinsics;
  Eigen::Vector2d n((u - k.cx) / k.fx, (v - k.cy) / k.fy);
  for (int it = 0; it < 20; ++it) {
    cv::Point2d px;
    if (!cam.project({n.x(), n.y(), 1}, px)) break;
    n.x() -= (px.x - u) / k.fx * 0.9;
    n.y() -= (px.y - v) / k.fy * 0.9;
  }
  const Eigen::Vector3d d = wfc.linear() * Eigen::Vector3d(n.x(), n.y(), 1);
  const Eigen::Vector3d o = wfc.translation();
  return o + (-o.z() / d.z()) * d;
}

inline RenderedScene render_scene(const hal::CameraRenderer& cam, const SceneSpec& spec,
                                  std::uint64_t seed, double t_s = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto uni = [&](double a, double b) { return a + (b - a) * u01(rng); };
  const auto& k = cam.config().intrinsics;
  RenderedScene out;
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(uni(-3.14, 3.14), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(uni(-1, 1) * spec.max_tilt_rad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(uni(-1, 1) * spec.max_tilt_rad, Eigen::Vector3d::UnitX()));
  out.world_from_camera = hal::nadir_camera_pose({uni(-20, 20), uni(-20, 20), spec.height_m}, q);
  const Eigen::Vector3d axis = out.world_from_camera.linear().col(2);
  out.altitude_m = spec.height_m / std::abs(axis.z());
  const Eigen::Isometry3d cam_from_world = out.world_from_camera.inverse();

  // Objects at random pixels (kept apart on the ground), drop box first so discs draw on top.
  std::vector<Eigen::Vector3d> taken;
  auto free_at = [&](const Eigen::Vector3d& p, double clearance) {
    for (const auto& t : taken)
      if ((t - p).head<2>().norm() < clearance) return false;
    return true;
  };
  auto random_ground = [&](double margin_px) {
    return ground_at(cam, out.world_from_camera, uni(margin_px, k.width - 1 - margin_px),
                     uni(margin_px, k.height - 1 - margin_px));
  };
  if (spec.dropbox) {
    const Eigen::Vector3d p = random_ground(0);
    out.scene.bodies.push_back({B::KIND_DROPBOX, 0, p, uni(0, 3), 1.0, 0});
    taken.push_back(p);
    taken.push_back(p);
  }
  for (int i = 0; i < spec.large; ++i) {
    const Eigen::Vector3d p = random_ground(0);
    const double heading = uni(0, 3.14);
    out.scene.bodies.push_back({B::KIND_LARGE_OBJECT, 5, p, heading, 2.0, 0.15});
    for (double s = -1; s <= 1; s += 0.25)
      taken.push_back(p + s * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0));
  }
  for (int i = 0, tries = 0; i < spec.discs && tries < 500; ++tries) {
    Eigen::Vector3d p = random_ground(-20);
    if (!free_at(p, 0.6)) continue;
    taken.push_back(p);
    const auto colour = static_cast<std::int8_t>(1 + i % 4);
    out.scene.bodies.push_back({B::KIND_SMALL_OBJECT, colour, p, 0, spec.disc_diameter_m, 0});
    TruthDisc d;
    d.colour = colour;
    d.enu = p;
    d.camera = cam_from_world * p;
    cam.project(d.camera, d.pixel);
    // Visible when every outline point projects 3 px inside.
    d.fully_visible = true;
    for (int a = 0; a < 16; ++a) {
      const double ang = a * 2 * M_PI / 16;
      const Eigen::Vector3d e =
          p + spec.disc_diameter_m / 2 * Eigen::Vector3d(std::cos(ang), std::sin(ang), 0);
      cv::Point2d px;
      if (!cam.project(cam_from_world * e, px) || px.x < 3 || px.y < 3 || px.x > k.width - 4 ||
          px.y > k.height - 4)
        d.fully_visible = false;
    }
    out.discs.push_back(d);
    ++i;
  }
  cam.render(out.scene, out.world_from_camera, t_s, out.bgr);
  return out;
}

// --- frames unlike the renderer's defaults ---------------------------------------------------

inline void blur(cv::Mat& img, double sigma_px) { cv::GaussianBlur(img, img, {0, 0}, sigma_px); }

inline void add_noise(cv::Mat& img, double sigma, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(img.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat wide;
  img.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(img, CV_8UC3);
}

// Per-channel gains (exposure and colour cast), saturating like a sensor.
inline void gains(cv::Mat& img, double b, double g, double r) {
  cv::multiply(img, cv::Scalar(b, g, r), img);
}

// Another ground under the objects: pixels where the scene differs from the same frame without
// objects keep the objects, the rest becomes `ground` (same size).
inline void replace_ground(cv::Mat& img, const cv::Mat& without_objects, const cv::Mat& ground) {
  cv::Mat diff, mask;
  cv::absdiff(img, without_objects, diff);
  cv::cvtColor(diff, mask, cv::COLOR_BGR2GRAY);
  cv::Mat out = ground.clone();
  img.copyTo(out, mask > 0);
  img = out;
}

// Grey concrete: blotchy low-frequency brightness with fine grain, neutral colour.
inline cv::Mat concrete_ground(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(size.height / 64 + 2, size.width / 64 + 2, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, 100, 180);
  cv::Mat big;
  cv::resize(coarse, big, size, 0, 0, cv::INTER_CUBIC);
  cv::Mat grain(size, CV_32F);
  rng.fill(grain, cv::RNG::NORMAL, 0, 12);
  big += grain;
  cv::Mat g8, out;
  big.convertTo(g8, CV_8U);
  cv::cvtColor(g8, out, cv::COLOR_GRAY2BGR);
  return out;
}

// Tiles: a checkerboard of warm and cool paving with dark joints (strong edges, some colour).
inline cv::Mat tiled_ground(cv::Size size, int tile_px) {
  cv::Mat out(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const bool joint = x % tile_px < 3 || y % tile_px < 3;
      const bool odd = ((x / tile_px) + (y / tile_px)) % 2 != 0;
      out.at<cv::Vec3b>(y, x) = joint ? cv::Vec3b(40, 40, 45)
                                : odd ? cv::Vec3b(120, 135, 150)
                                      : cv::Vec3b(165, 160, 150);
    }
  return out;
}

}  // namespace aerie::perception::testing
