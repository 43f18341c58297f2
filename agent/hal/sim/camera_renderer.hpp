// The simulated nadir camera's renderer: the sim backend's camera driver. SimHal (the
// simulator's own HAL, sim/sim_hal.hpp) and RemoteCamera (an agent process's camera,
// remote_camera.hpp) draw their frames with it. It renders one frame from the world state (the
// bodies with their kinds, colours and positions, and the camera's pose) with a pinhole + radial
// (k1, k2) or an equidistant fisheye model:
//   * the ground: a seeded, tileable noise texture (cached at construction), sampled once per
//     ds x ds pixel block (ground_downsample): the block centre's undistorted ray (precomputed)
//     meets the plane z = 0 (the ground-plane homography), one bilinear cv::remap of the texture
//     at those coordinates, and each sample fills its block (nearest upsampling);
//   * the objects, the drop box and the Challenge 1 platform (deck, circle, cross): their outlines
//     sampled in 3-D, projected through the exact distortion model and filled with
//     cv::fillConvexPoly (sub-pixel vertices), in their true colours times the lighting gains;
//   * lighting: a brightness and white-balance gain that vary slowly with the frame time, with
//     phases from the seed (off: neutral, gains 1).
// Single thread; no state changes while rendering, so a frame is a function of (config, seed,
// scene, pose, time).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "agent/hal/hal.hpp"
#include "agent/hal/sim/camera_params.hpp"

namespace aerie::hal {

struct CameraConfig {
  CameraIntrinsics intrinsics;
  std::uint64_t seed = 1;
  bool lighting_variation = true;
  double brightness_amplitude = 0.15;  // [-] relative
  double white_balance_amplitude = 0.08;
  double lighting_period_s = 60;     // [s]
  double texture_m_per_px = 0.04;    // [m] ground texture resolution
  int texture_size_px = 1024;        // tile side (power of two not required)
  int ground_downsample = 4;         // the ground is sampled once per ds x ds pixel block
  double max_view_angle_rad = 1.30;  // rays beyond this (fisheye) show the horizon colour
};

// The renderer's part of a scenario camera (the rate and mounting are the caller's), with the
// texture and lighting seed `seed`.
CameraConfig camera_config(const CameraParams& params, std::uint64_t seed);
// The seed SimHal and RemoteCamera give MAV `mav_id`'s renderer in a scenario seeded
// `scenario_seed`.
std::uint64_t camera_seed(std::uint64_t scenario_seed, int mav_id);

// Challenge 3: 2048 x 1536 pinhole, about 90 deg horizontal field of view, mild barrel distortion
// (CameraParams::ch3(), seed 1).
CameraConfig ch3_camera();
// Challenge 1: 752 x 480 equidistant fisheye, about 150 deg diagonal (CameraParams::ch1()).
CameraConfig ch1_camera();

// One renderable body (ObjectState / PlatformState reduced to what the camera sees).
struct SceneBody {
  std::int8_t kind = 1;                                // body_state_t::KIND_*
  std::int8_t color = 0;                               // object_color_t
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu] centre of the top face
  double heading = 0;                                  // [rad] long axis (large), deck x axis
  double size_m = 0.2;    // disc diameter, large-object length, box or deck side
  double width_m = 0.15;  // large objects only
};

struct CameraScene {
  std::vector<SceneBody> bodies;
};

// A renderable body of kind `kind` (body_state_t::KIND_*, not KIND_MAV) with its sizes from the
// scenario's `sizes` (small disc diameter, drop box side, platform deck side, large objects).
// `position`: [m] [enu] top face centre (deck centre); `heading`: [rad] about enu z.
SceneBody scene_body(std::int8_t kind, std::int8_t color, const Eigen::Vector3d& position,
                     double heading, const SceneSizes& sizes);
// (scene_from_world(), the visible bodies of a World, is in sim/sim_hal.hpp.)

// OpenCV camera frame (x right, y down, z forward) of a nadir camera on a MAV: image up is body
// forward. Returns world <- camera.
Eigen::Isometry3d nadir_camera_pose(const Eigen::Vector3d& position_enu,
                                    const Eigen::Quaterniond& enu_from_body);
// The mounting as a transform: body <- camera (OpenCV camera frame).
Eigen::Isometry3d body_from_camera(const CameraMount& mount);
// world (enu) <- camera of a camera mounted by `mount` on a MAV at `position_enu` [m] with
// attitude `enu_from_body`. With the default mount this is nadir_camera_pose().
Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position_enu,
                              const Eigen::Quaterniond& enu_from_body, const CameraMount& mount);

class CameraRenderer {
 public:
  explicit CameraRenderer(CameraConfig config);

  const CameraConfig& config() const { return config_; }
  // Renders into `out` (CV_8UC3 BGR, width x height, reallocated if needed).
  // `world_from_camera`: OpenCV camera frame -> enu. `t_s`: frame time for the lighting.
  void render(const CameraScene& scene, const Eigen::Isometry3d& world_from_camera, double t_s,
              cv::Mat& out) const;

  // Pixel of a camera-frame point under the camera's model (false if behind the camera or beyond
  // the maximum view angle).
  bool project(const Eigen::Vector3d& p_camera, cv::Point2d& pixel) const;
  // Lighting gains (B, G, R) at time t.
  cv::Vec3d gains(double t_s) const;
  // True colour (BGR) of an object_color_t value under neutral lighting.
  static cv::Vec3b true_color(std::int8_t color);

 private:
  void draw_polygon(cv::Mat& out, const std::vector<Eigen::Vector3d>& world_pts,
                    const Eigen::Isometry3d& camera_from_world, cv::Vec3d color) const;

  CameraConfig config_;
  cv::Mat texture_;      // CV_8UC3 tile
  cv::Mat rays_;         // CV_32FC2: undistorted (x, y) of each ground sample
  cv::Mat beyond_view_;  // CV_8U: 1 where the sample is beyond max_view_angle_rad
  cv::Size ground_size_;
  double phase_b_ = 0, phase_r_ = 0, phase_l_ = 0;
};

}  // namespace aerie::hal
