// The simulated camera's settings as a scenario file gives them (the keys of aerie-sim's scenario,
// documented by `aerie-sim --print-scenario-keys` and deploy/scenarios/ch3.yaml): a camera's
// model, resolution, intrinsics, distortion, rate, lighting, texture and mounting, each MAV's
// camera, and the sizes the renderer draws the objects with. The simulator's scenario loader
// (sim/scenario.hpp) reads these keys through this file, and so does an agent process whose sim
// backend renders its own camera (`aerie-agent --hal sim --scenario FILE`), so both see the same
// camera from the same file.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>

#include "agent/hal/hal.hpp"
#include "protocol/config.hpp"

namespace aerie::hal {

// How the camera sits on the MAV. The reference is the nadir mounting: optical axis along body -z,
// image up (-y of the OpenCV camera frame) along body forward (+x). The angles rotate the camera
// about the body axes (x forward, y left, z up) from there:
// body_from_camera = Rz(yaw) Ry(pitch) Rx(roll) * nadir, so a negative pitch_deg tilts the view
// forward (the optical axis toward body +x), a positive roll_deg toward body +y (left).
struct CameraMount {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // [m] [body] optical centre
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;     // [deg] about body x, y, z
};

// The nadir camera of a MAV. Presets: ch3() 2048 x 1536 pinhole with radial distortion
// at 5 Hz; ch1() 752 x 480 equidistant fisheye at 50 Hz. Rendering happens only where a handler
// takes frames (SimHal in lockstep, RemoteCamera in an agent process).
struct CameraParams {
  bool enabled = true;
  double rate_hz = 5;                // [Hz] simulated time
  hal::CameraIntrinsics intrinsics;  // model, resolution [px], fx fy cx cy [px], k1 k2 [-]
  double max_view_angle_rad = 1.30;  // rays beyond this angle to the axis show the horizon
  int ground_downsample = 4;         // ground sampled once per ds x ds pixel block, >= 1
  bool lighting_variation = true;
  double brightness_amplitude = 0.15;  // [-] relative
  double white_balance_amplitude = 0.08;
  double lighting_period_s = 60;   // [s]
  double texture_m_per_px = 0.04;  // [m] ground texture resolution
  int texture_size_px = 1024;      // ground texture tile side
  CameraMount mount;

  static CameraParams ch3();
  static CameraParams ch1();
  // The camera keys (`preset`, `model`, `resolution`, `intrinsics`, `distortion`, ...;
  // deploy/scenarios/ch3.yaml) of the map `c` over `base` (a `preset` key replaces `base` first):
  // what a scenario's `camera` section, a MAV's own `camera`, and a camera file of `aerie detect`
  // hold. Keys are marked read; the caller rejects unknown ones.
  // @throws ConfigError naming file, line, column and key for a bad value.
  static CameraParams from_config(const Config& c, const CameraParams& base);
};

// The sizes the camera draws the scenario's bodies with (their appearance; their colours are
// object_color_t's, their poses the world's).
struct SceneSizes {
  double small_diameter_m = 0.2;  // [m] small discs (objects.small_diameter_m)
  double dropbox_size_m = 1.0;    // [m] side of the drop box's opening (objects.dropbox_size_m)
  double deck_size_m = 1.5;       // [m] side of the Challenge 1 platform's deck (platform.size_m)
  double large_length_m = 2.0;    // [m] large objects (fixed by the rules)
  double large_width_m = 0.15;    // [m]
  bool operator==(const SceneSizes&) const = default;
};

// What a scenario file says about the cameras: every MAV's camera and the bodies' sizes.
struct ScenarioCameras {
  // Every MAV's camera unless it has its own: the `camera` section over the ch1() preset when
  // the platform is enabled, ch3() otherwise.
  CameraParams camera = CameraParams::ch3();
  std::map<int, CameraParams> mav_cameras;  // `camera` of a `mavs` item (over `camera`), by id
  SceneSizes sizes;

  // The camera of MAV `mav_id` (the scenario's for an id without its own, or not in the list).
  const CameraParams& camera_for(int mav_id) const {
    const auto it = mav_cameras.find(mav_id);
    return it != mav_cameras.end() ? it->second : camera;
  }
};

// Reads `camera`, `mavs[].id`, `mavs[].camera`, `platform.enabled`, `platform.size_m`,
// `objects.small_diameter_m` and `objects.dropbox_size_m` of a whole scenario file `scenario`
// and marks them read; every other key is left to the simulator's loader (the caller decides
// whether to reject_unknown()).
// @throws ConfigError naming file, line, column and key for a bad value (sizes must be positive).
ScenarioCameras read_scenario_cameras(const Config& scenario);
// The same, of the scenario file `file`. @throws ConfigError as Config::load and the above.
ScenarioCameras load_scenario_cameras(const std::filesystem::path& file);

}  // namespace aerie::hal
