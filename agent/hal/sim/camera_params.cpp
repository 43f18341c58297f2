#include "agent/hal/sim/camera_params.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace aerie::hal {
namespace {

using Model = CameraIntrinsics::Model;
constexpr double kDeg = std::numbers::pi / 180;

void read(const Config& c, std::string_view key, double& v) { v = c.get_or<double>(key, v); }
void read(const Config& c, std::string_view key, int& v) { v = c.get_or<int>(key, v); }
void read(const Config& c, std::string_view key, bool& v) { v = c.get_or<bool>(key, v); }

void positive(const Config& c, std::string_view key, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw c.error(key, "must be positive");
}

Eigen::Vector3d vec3(const Config& c, std::string_view key, Eigen::Vector3d fallback) {
  if (!c.has(key)) return fallback;
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 3) throw c.error(key, "expected 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}

void rate(const Config& c, double& r) {
  read(c, "rate_hz", r);
  positive(c, "rate_hz", r);
}

Model model_of(const Config& c, std::string_view key, Model fallback) {
  if (!c.has(key)) return fallback;
  const auto v = c.get<std::string>(key);
  if (v == "pinhole_radial") return Model::kPinholeRadial;
  if (v == "equidistant") return Model::kEquidistant;
  throw c.error(key, "expected pinhole_radial or equidistant, got '" + v + "'");
}

// Camera keys over `base` (the preset, the scenario's camera for a MAV's own).
CameraParams read_camera(const Config& c, CameraParams v) {
  if (c.has("preset")) {
    const auto p = c.get<std::string>("preset");
    if (p == "ch3")
      v = CameraParams::ch3();
    else if (p == "ch1")
      v = CameraParams::ch1();
    else
      throw c.error("preset", "expected ch3 or ch1, got '" + p + "'");
  }
  read(c, "enabled", v.enabled);
  rate(c, v.rate_hz);
  auto& k = v.intrinsics;
  k.model = model_of(c, "model", k.model);
  if (c.has("resolution")) {
    const auto r = c.get<std::vector<int>>("resolution");
    if (r.size() != 2 || r[0] < 2 || r[1] < 2 || r[0] > 16384 || r[1] > 16384)
      throw c.error("resolution", "expected [width, height] in pixels, each 2..16384");
    // Same field of view and principal point in relative terms, at the new size.
    const double sx = r[0] / static_cast<double>(k.width),
                 sy = r[1] / static_cast<double>(k.height);
    k.fx *= sx;
    k.fy *= sy;
    k.cx = (k.cx + 0.5) * sx - 0.5;
    k.cy = (k.cy + 0.5) * sy - 0.5;
    k.width = r[0];
    k.height = r[1];
  }
  if (c.has("fov_deg") && c.has("intrinsics"))
    throw c.error("fov_deg", "give either fov_deg or intrinsics, not both");
  if (c.has("fov_deg")) {
    const double fov = c.get<double>("fov_deg") * kDeg;
    const double limit = k.model == Model::kEquidistant ? 2 * std::numbers::pi : std::numbers::pi;
    if (!(fov > 0 && fov < limit))
      throw c.error("fov_deg",
                    k.model == Model::kEquidistant ? "must be in (0, 360)" : "must be in (0, 180)");
    const double half_w = k.width / 2.0;
    k.fx = k.fy = k.model == Model::kEquidistant ? half_w / (fov / 2) : half_w / std::tan(fov / 2);
    k.cx = (k.width - 1) / 2.0;
    k.cy = (k.height - 1) / 2.0;
  }
  if (auto i = c.child_if("intrinsics")) {
    read(*i, "fx", k.fx);
    positive(*i, "fx", k.fx);
    read(*i, "fy", k.fy);
    positive(*i, "fy", k.fy);
    read(*i, "cx", k.cx);
    read(*i, "cy", k.cy);
  }
  if (auto d = c.child_if("distortion")) {
    read(*d, "k1", k.k1);
    read(*d, "k2", k.k2);
    if (k.model == Model::kEquidistant && (k.k1 != 0 || k.k2 != 0))
      throw d->error("", "k1, k2 apply to the pinhole_radial model only");
  }
  if (c.has("max_view_angle_deg")) {
    v.max_view_angle_rad = c.get<double>("max_view_angle_deg") * kDeg;
    if (!(v.max_view_angle_rad > 0) || v.max_view_angle_rad > std::numbers::pi)
      throw c.error("max_view_angle_deg", "must be in (0, 180]");
  }
  read(c, "ground_downsample", v.ground_downsample);
  if (v.ground_downsample < 1 || v.ground_downsample > 64)
    throw c.error("ground_downsample", "must be 1..64");
  if (auto l = c.child_if("lighting")) {
    read(*l, "variation", v.lighting_variation);
    read(*l, "brightness_amplitude", v.brightness_amplitude);
    read(*l, "white_balance_amplitude", v.white_balance_amplitude);
    read(*l, "period_s", v.lighting_period_s);
    positive(*l, "period_s", v.lighting_period_s);
  }
  if (auto t = c.child_if("texture")) {
    read(*t, "m_per_px", v.texture_m_per_px);
    positive(*t, "m_per_px", v.texture_m_per_px);
    read(*t, "size_px", v.texture_size_px);
    if (v.texture_size_px < 16 || v.texture_size_px > 8192)
      throw t->error("size_px", "must be 16..8192");
  }
  if (auto m = c.child_if("mount")) {
    v.mount.offset_m = vec3(*m, "offset_m", v.mount.offset_m);
    read(*m, "roll_deg", v.mount.roll_deg);
    read(*m, "pitch_deg", v.mount.pitch_deg);
    read(*m, "yaw_deg", v.mount.yaw_deg);
  }
  return v;
}

}  // namespace

CameraParams CameraParams::from_config(const Config& c, const CameraParams& base) {
  return read_camera(c, base);
}

CameraParams CameraParams::ch3() {
  CameraParams c;
  c.rate_hz = 5;
  auto& k = c.intrinsics;
  k.model = Model::kPinholeRadial;
  k.width = 2048;
  k.height = 1536;
  k.fx = k.fy = 1024;  // 90 deg horizontal
  k.cx = 1023.5;
  k.cy = 767.5;
  k.k1 = -0.08;
  k.k2 = 0.01;
  c.max_view_angle_rad = 1.30;
  c.ground_downsample = 4;
  return c;
}

CameraParams CameraParams::ch1() {
  CameraParams c;
  c.rate_hz = 50;
  auto& k = c.intrinsics;
  k.model = Model::kEquidistant;
  k.width = 752;
  k.height = 480;
  k.fx = k.fy = 338;  // half diagonal 443 px = 1.31 rad
  k.cx = 375.5;
  k.cy = 239.5;
  k.k1 = k.k2 = 0;
  c.max_view_angle_rad = 1.25;
  c.ground_downsample = 2;
  return c;
}

ScenarioCameras read_scenario_cameras(const Config& scenario) {
  ScenarioCameras s;
  bool platform = false;
  if (auto p = scenario.child_if("platform")) {
    platform = p->get_or<bool>("enabled", true);  // a `platform` section enables it
    read(*p, "size_m", s.sizes.deck_size_m);
    positive(*p, "size_m", s.sizes.deck_size_m);
  }
  if (auto o = scenario.child_if("objects")) {
    read(*o, "small_diameter_m", s.sizes.small_diameter_m);
    positive(*o, "small_diameter_m", s.sizes.small_diameter_m);
    read(*o, "dropbox_size_m", s.sizes.dropbox_size_m);
    positive(*o, "dropbox_size_m", s.sizes.dropbox_size_m);
  }
  s.camera = platform ? CameraParams::ch1() : CameraParams::ch3();
  if (auto c = scenario.child_if("camera")) s.camera = read_camera(*c, s.camera);
  if (scenario.has("mavs"))
    for (const Config& m : scenario.children("mavs"))
      if (auto c = m.child_if("camera"))
        s.mav_cameras[m.get<int>("id")] = read_camera(*c, s.camera);
  return s;
}

ScenarioCameras load_scenario_cameras(const std::filesystem::path& file) {
  return read_scenario_cameras(Config::load(file));
}

}  // namespace aerie::hal
