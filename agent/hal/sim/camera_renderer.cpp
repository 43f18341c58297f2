#include "agent/hal/sim/camera_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <utility>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"

namespace aerie::hal {
namespace {

using B = aerie_msgs::body_state_t;
using C = aerie_msgs::object_color_t;
using Model = CameraIntrinsics::Model;

constexpr double kTwoPi = 2 * std::numbers::pi;
const cv::Vec3d kHorizon(200, 190, 180);  // BGR beyond the maximum view angle
const cv::Vec3d kDeck(70, 70, 70), kMarking(235, 235, 235);
const cv::Vec3d kBoxWall(60, 90, 120), kBoxInside(30, 45, 60);
// Platform markings [m]: a ring and a cross with 15 cm bars (MBZIRC.md).
constexpr double kRingOuter = 0.60, kRingInner = 0.50, kCrossHalfLength = 0.60,
                 kCrossHalfWidth = 0.075;

// Tileable value noise, several octaves, into a sand/grass coloured BGR tile.
cv::Mat make_texture(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.F, 1.F);
  cv::Mat lum(n, n, CV_32F, cv::Scalar(0)), tint(n, n, CV_32F, cv::Scalar(0));
  for (cv::Mat* m : {&lum, &tint}) {
    float amp = 1.F, total = 0.F;
    for (int cells = 4; cells <= n / 2 && cells <= 256; cells *= 2) {
      std::vector<float> g(static_cast<std::size_t>(cells * cells));
      for (float& v : g) v = u(rng);
      const float scale = static_cast<float>(cells) / static_cast<float>(n);
      for (int y = 0; y < n; ++y) {
        const float fy = static_cast<float>(y) * scale;
        const int y0 = static_cast<int>(fy) % cells, y1 = (y0 + 1) % cells;
        const float ty = fy - std::floor(fy);
        auto* row = m->ptr<float>(y);
        for (int x = 0; x < n; ++x) {
          const float fx = static_cast<float>(x) * scale;
          const int x0 = static_cast<int>(fx) % cells, x1 = (x0 + 1) % cells;
          const float tx = fx - std::floor(fx);
          const float a = g[static_cast<std::size_t>(y0 * cells + x0)],
                      b = g[static_cast<std::size_t>(y0 * cells + x1)],
                      c = g[static_cast<std::size_t>(y1 * cells + x0)],
                      d = g[static_cast<std::size_t>(y1 * cells + x1)];
          row[x] += amp * ((a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty);
        }
      }
      total += amp;
      amp *= 0.55F;
    }
    *m /= total;
  }
  cv::Mat out(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    const auto* l = lum.ptr<float>(y);
    const auto* t = tint.ptr<float>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < n; ++x) {
      const float v = 70.F + 90.F * l[x];  // brightness
      const float k = t[x];                // 0: grass, 1: sand
      o[x] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(v * (0.70F + 0.05F * k)),
                       cv::saturate_cast<std::uint8_t>(v * (1.00F - 0.05F * k)),
                       cv::saturate_cast<std::uint8_t>(v * (0.80F + 0.25F * k)));
    }
  }
  return out;
}

// Undistorted normalised coordinates of a distorted pixel (false beyond the view angle).
bool undistort(const CameraIntrinsics& k, double max_angle, double u, double v, double& x,
               double& y) {
  const double xd = (u - k.cx) / k.fx, yd = (v - k.cy) / k.fy;
  if (k.model == Model::kEquidistant) {
    const double theta = std::hypot(xd, yd);
    if (theta >= max_angle) return false;
    const double s = theta < 1e-12 ? 1.0 : std::tan(theta) / theta;
    x = xd * s;
    y = yd * s;
    return true;
  }
  x = xd;
  y = yd;
  for (int i = 0; i < 30; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1 + k.k1 * r2 + k.k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  return std::atan(std::hypot(x, y)) < max_angle;
}

}  // namespace

CameraConfig camera_config(const CameraParams& p, std::uint64_t seed) {
  CameraConfig c;
  c.intrinsics = p.intrinsics;
  c.seed = seed;
  c.lighting_variation = p.lighting_variation;
  c.brightness_amplitude = p.brightness_amplitude;
  c.white_balance_amplitude = p.white_balance_amplitude;
  c.lighting_period_s = p.lighting_period_s;
  c.texture_m_per_px = p.texture_m_per_px;
  c.texture_size_px = p.texture_size_px;
  c.ground_downsample = p.ground_downsample;
  c.max_view_angle_rad = p.max_view_angle_rad;
  return c;
}

std::uint64_t camera_seed(std::uint64_t scenario_seed, int mav_id) {
  return derive_seed(scenario_seed, 0xCA3E7A, static_cast<std::uint64_t>(mav_id));
}

CameraConfig ch3_camera() { return camera_config(CameraParams::ch3(), 1); }
CameraConfig ch1_camera() { return camera_config(CameraParams::ch1(), 1); }

SceneBody scene_body(std::int8_t kind, std::int8_t color, const Eigen::Vector3d& position,
                     double heading, const SceneSizes& sizes) {
  SceneBody b;
  b.kind = kind;
  b.color = color;
  b.position = position;
  b.heading = heading;
  if (kind == B::KIND_LARGE_OBJECT) {
    b.size_m = sizes.large_length_m;
    b.width_m = sizes.large_width_m;
  } else if (kind == B::KIND_DROPBOX) {
    b.size_m = sizes.dropbox_size_m;
  } else if (kind == B::KIND_PLATFORM) {
    b.size_m = sizes.deck_size_m;
  } else {
    b.size_m = sizes.small_diameter_m;
  }
  return b;
}

Eigen::Isometry3d nadir_camera_pose(const Eigen::Vector3d& position_enu,
                                    const Eigen::Quaterniond& enu_from_body) {
  Eigen::Matrix3d body_from_camera;
  body_from_camera << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = enu_from_body.toRotationMatrix() * body_from_camera;
  t.translation() = position_enu;
  return t;
}

Eigen::Isometry3d body_from_camera(const CameraMount& mount) {
  constexpr double kDeg = std::numbers::pi / 180;
  Eigen::Isometry3d t =
      nadir_camera_pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());  // nadir
  const Eigen::Quaterniond r(Eigen::AngleAxisd(mount.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(mount.pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(mount.roll_deg * kDeg, Eigen::Vector3d::UnitX()));
  t.linear() = r.toRotationMatrix() * t.linear();
  t.translation() = mount.offset_m;
  return t;
}

Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position_enu,
                              const Eigen::Quaterniond& enu_from_body, const CameraMount& mount) {
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  world_from_body.linear() = enu_from_body.toRotationMatrix();
  world_from_body.translation() = position_enu;
  return world_from_body * body_from_camera(mount);
}

cv::Vec3b CameraRenderer::true_color(std::int8_t color) {
  switch (color) {
    case C::RED:
      return {30, 30, 210};
    case C::GREEN:
      return {40, 170, 40};
    case C::BLUE:
      return {200, 70, 30};
    case C::YELLOW:
      return {30, 210, 230};
    case C::ORANGE:
      return {20, 120, 245};
    default:
      return {128, 128, 128};
  }
}

CameraRenderer::CameraRenderer(CameraConfig config) : config_(std::move(config)) {
  const auto& k = config_.intrinsics;
  std::mt19937_64 rng(derive_seed(config_.seed, 0xCA3E7A));
  texture_ = make_texture(config_.texture_size_px, rng());
  // Pad by half a tile on each side (still periodic): a footprint within half a tile of the
  // camera stays inside the image and remap takes its fast path, not the border's.
  const int half = config_.texture_size_px / 2;
  cv::copyMakeBorder(texture_, texture_, half, half, half, half, cv::BORDER_WRAP);
  std::uniform_real_distribution<double> ph(0, kTwoPi);
  phase_l_ = ph(rng);
  phase_b_ = ph(rng);
  phase_r_ = ph(rng);

  // Undistorted ray of each ground sample: the centre of a ds x ds block of output pixels.
  const int ds = std::max(1, config_.ground_downsample);
  ground_size_ = cv::Size((k.width + ds - 1) / ds, (k.height + ds - 1) / ds);
  rays_.create(ground_size_, CV_32FC2);
  beyond_view_ = cv::Mat::zeros(ground_size_, CV_8U);
  for (int j = 0; j < ground_size_.height; ++j)
    for (int i = 0; i < ground_size_.width; ++i) {
      double x = 0, y = 0;
      const bool ok = undistort(k, config_.max_view_angle_rad, ds * (i + 0.5) - 0.5,
                                ds * (j + 0.5) - 0.5, x, y);
      rays_.at<cv::Vec2f>(j, i) =
          ok ? cv::Vec2f(static_cast<float>(x), static_cast<float>(y)) : cv::Vec2f(0, 0);
      if (!ok) beyond_view_.at<std::uint8_t>(j, i) = 1;
    }
}

cv::Vec3d CameraRenderer::gains(double t_s) const {
  if (!config_.lighting_variation) return {1, 1, 1};
  const double w = kTwoPi / config_.lighting_period_s;
  const double l = 1 + config_.brightness_amplitude * std::sin(w * t_s + phase_l_);
  const double b = 1 + config_.white_balance_amplitude * std::sin(0.61 * w * t_s + phase_b_);
  const double r = 1 + config_.white_balance_amplitude * std::sin(0.43 * w * t_s + phase_r_);
  return {l * b, l, l * r};
}

bool CameraRenderer::project(const Eigen::Vector3d& p, cv::Point2d& pixel) const {
  const auto& k = config_.intrinsics;
  if (p.z() <= 1e-6) return false;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r = std::hypot(x, y);
  const double theta = std::atan(r);
  if (theta > config_.max_view_angle_rad) return false;
  double xd = x, yd = y;
  if (k.model == Model::kEquidistant) {
    const double s = r < 1e-12 ? 1.0 : theta / r;
    xd = x * s;
    yd = y * s;
  } else {
    const double r2 = r * r;
    const double f = 1 + k.k1 * r2 + k.k2 * r2 * r2;
    xd = x * f;
    yd = y * f;
  }
  pixel = {k.fx * xd + k.cx, k.fy * yd + k.cy};
  return true;
}

void CameraRenderer::draw_polygon(cv::Mat& out, const std::vector<Eigen::Vector3d>& world_pts,
                                  const Eigen::Isometry3d& camera_from_world,
                                  cv::Vec3d color) const {
  constexpr int kShift = 4;
  constexpr double kScale = 1 << kShift;
  const double w = out.cols, h = out.rows;
  thread_local std::vector<cv::Point2d> image_pts;
  image_pts.clear();
  double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
  for (const auto& pw : world_pts) {
    cv::Point2d px;
    if (!project(camera_from_world * pw, px)) return;
    umin = std::min(umin, px.x);
    umax = std::max(umax, px.x);
    vmin = std::min(vmin, px.y);
    vmax = std::max(vmax, px.y);
    image_pts.push_back(px);
  }
  if (umax < -1 || vmax < -1 || umin > w || vmin > h) return;
  if (umax - umin > 8 * w || vmax - vmin > 8 * h) return;
  // cv::fillConvexPoly fills every pixel its edges touch, which grows a shape by about half a
  // pixel all round (a 20 px disc by 4 % in area): every edge moves half a pixel inwards (mitred
  // vertices), so the shape keeps its true area, as a camera thresholded at half coverage sees it.
  const std::size_t n = image_pts.size();
  double twice_area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2d& a = image_pts[i];
    const cv::Point2d& b = image_pts[(i + 1) % n];
    twice_area += a.x * b.y - a.y * b.x;
  }
  const double inward = twice_area > 0 ? 1.0 : -1.0;  // left normals point inside when CCW
  auto normal = [&](const cv::Point2d& a, const cv::Point2d& b) {
    const cv::Point2d d = b - a;
    const double len = std::hypot(d.x, d.y);
    return len > 1e-9 ? cv::Point2d(-d.y, d.x) * (inward / len) : cv::Point2d(0, 0);
  };
  std::vector<cv::Point> pts;
  pts.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2d& v = image_pts[i];
    const cv::Point2d n1 = normal(image_pts[(i + n - 1) % n], v);
    const cv::Point2d n2 = normal(v, image_pts[(i + 1) % n]);
    const double c = std::max(0.2, 1 + n1.dot(n2));
    const cv::Point2d q = v + (n1 + n2) * (0.5 / c);
    pts.emplace_back(static_cast<int>(std::lround(q.x * kScale)),
                     static_cast<int>(std::lround(q.y * kScale)));
  }
  cv::fillConvexPoly(out, pts, cv::Scalar(color[0], color[1], color[2]), cv::LINE_8, kShift);
}

void CameraRenderer::render(const CameraScene& scene, const Eigen::Isometry3d& world_from_camera,
                            double t_s, cv::Mat& out) const {
  const auto& k = config_.intrinsics;
  const cv::Vec3d g = gains(t_s);
  const Eigen::Isometry3d cam = world_from_camera.inverse();

  // Ground: each sample's ray meets the plane z = 0 at a texture coordinate (wrapped into the
  // tile); one bilinear cv::remap of the texture, the lighting gains, then each sample fills its
  // ds x ds block of the frame.
  const Eigen::Matrix3f r = world_from_camera.linear().cast<float>();
  const double tile = config_.texture_size_px * config_.texture_m_per_px;
  const Eigen::Vector3d cd = world_from_camera.translation();
  // The camera's position modulo the tile keeps the texture coordinates small; remap wraps.
  const auto cx = static_cast<float>(cd.x() - tile * std::floor(cd.x() / tile));
  const auto cy = static_cast<float>(cd.y() - tile * std::floor(cd.y() / tile));
  const auto cz = static_cast<float>(cd.z());
  const auto inv_s = static_cast<float>(1.0 / config_.texture_m_per_px);
  const auto half = static_cast<float>(config_.texture_size_px / 2);
  thread_local cv::Mat mx, my, ground;
  mx.create(ground_size_, CV_32F);
  my.create(ground_size_, CV_32F);
  int above_horizon = 0;
  for (int j = 0; j < ground_size_.height; ++j) {
    const auto* ray = rays_.ptr<float>(j);
    auto* px = mx.ptr<float>(j);
    auto* py = my.ptr<float>(j);
    for (int i = 0; i < ground_size_.width; ++i) {
      const float x = ray[2 * i], y = ray[2 * i + 1];
      const float dx = r(0, 0) * x + r(0, 1) * y + r(0, 2);
      const float dy = r(1, 0) * x + r(1, 1) * y + r(1, 2);
      float dz = r(2, 0) * x + r(2, 1) * y + r(2, 2);
      const bool up = !(dz < -1e-3F);
      above_horizon += up ? 1 : 0;
      dz = up ? -1e-3F : dz;
      const float lam = -cz / dz;
      px[i] = (cx + lam * dx) * inv_s + half;
      py[i] = -(cy + lam * dy) * inv_s + half + half * 2;
    }
  }
  cv::remap(texture_, ground, mx, my, cv::INTER_LINEAR, cv::BORDER_WRAP);
  const cv::Scalar horizon(kHorizon[0], kHorizon[1], kHorizon[2]);
  if (cz <= 0) ground.setTo(horizon);
  if (!beyond_view_.empty()) ground.setTo(horizon, beyond_view_);
  if (above_horizon > 0) {  // rare: a wide lens tilted far enough to see above the horizon
    for (int j = 0; j < ground_size_.height; ++j)
      for (int i = 0; i < ground_size_.width; ++i) {
        const auto* ray = rays_.ptr<float>(j) + 2 * i;
        if (!(r(2, 0) * ray[0] + r(2, 1) * ray[1] + r(2, 2) < -1e-3F))
          ground.at<cv::Vec3b>(j, i) = cv::Vec3b(200, 190, 180);
      }
  }
  if (g != cv::Vec3d(1, 1, 1)) cv::multiply(ground, cv::Scalar(g[0], g[1], g[2]), ground);
  out.create(k.height, k.width, CV_8UC3);
  const int ds = std::max(1, config_.ground_downsample);
  for (int j = 0; j < ground_size_.height; ++j) {
    const int v0 = j * ds;
    if (v0 >= k.height) break;
    const auto* src = ground.ptr<std::uint8_t>(j);
    auto* dst = out.ptr<std::uint8_t>(v0);
    int u = 0;
    // 4-byte stores (the 4th byte is overwritten by the next pixel) up to the last sample.
    for (int i = 0; i < ground_size_.width - 1; ++i, src += 3) {
      std::uint32_t px = 0;
      std::memcpy(&px, src, 4);
      for (int q = 0; q < ds; ++q, ++u) std::memcpy(dst + 3 * u, &px, 4);
    }
    for (; u < k.width; ++u) {
      dst[3 * u] = src[0];
      dst[3 * u + 1] = src[1];
      dst[3 * u + 2] = src[2];
    }
    for (int v = v0 + 1; v < std::min(k.height, v0 + ds); ++v)
      std::copy_n(dst, static_cast<std::size_t>(3 * k.width), out.ptr<std::uint8_t>(v));
  }

  // Bodies, outlines sampled in 3-D so the distortion bends them.
  std::vector<Eigen::Vector3d> poly;
  auto disc = [&](const Eigen::Vector3d& c, double radius, int n) {
    poly.clear();
    for (int i = 0; i < n; ++i) {
      const double a = kTwoPi * i / n;
      poly.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a), c.z());
    }
  };
  // Rectangle centred at c, half sizes along (heading) and across, `n` samples per edge.
  auto rect = [&](const Eigen::Vector3d& c, double heading, double half_along, double half_across,
                  int n) {
    poly.clear();
    const Eigen::Vector3d ax(std::cos(heading), std::sin(heading), 0);
    const Eigen::Vector3d ay(-ax.y(), ax.x(), 0);
    const double corners[5][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
    for (int e = 0; e < 4; ++e)
      for (int i = 0; i < n; ++i) {
        const double f = static_cast<double>(i) / n;
        const double a = corners[e][0] + f * (corners[e + 1][0] - corners[e][0]);
        const double b = corners[e][1] + f * (corners[e + 1][1] - corners[e][1]);
        poly.push_back(c + a * half_along * ax + b * half_across * ay);
      }
  };
  auto lit = [&](cv::Vec3d c) { return c.mul(g); };
  for (const SceneBody& b : scene.bodies) {
    switch (b.kind) {
      case B::KIND_SMALL_OBJECT:
        disc(b.position, b.size_m / 2, 32);
        draw_polygon(out, poly, cam, lit(cv::Vec3d(true_color(b.color))));
        break;
      case B::KIND_LARGE_OBJECT:
        rect(b.position, b.heading, b.size_m / 2, b.width_m / 2, 8);
        draw_polygon(out, poly, cam, lit(cv::Vec3d(true_color(b.color))));
        break;
      case B::KIND_DROPBOX:
        rect(b.position, b.heading, b.size_m / 2, b.size_m / 2, 6);
        draw_polygon(out, poly, cam, lit(kBoxWall));
        rect(b.position, b.heading, b.size_m / 2 - 0.05, b.size_m / 2 - 0.05, 6);
        draw_polygon(out, poly, cam, lit(kBoxInside));
        break;
      case B::KIND_PLATFORM:
        rect(b.position, b.heading, b.size_m / 2, b.size_m / 2, 8);
        draw_polygon(out, poly, cam, lit(kDeck));
        disc(b.position, kRingOuter, 48);
        draw_polygon(out, poly, cam, lit(kMarking));
        disc(b.position, kRingInner, 48);
        draw_polygon(out, poly, cam, lit(kDeck));
        rect(b.position, b.heading, kCrossHalfLength, kCrossHalfWidth, 8);
        draw_polygon(out, poly, cam, lit(kMarking));
        rect(b.position, b.heading + std::numbers::pi / 2, kCrossHalfLength, kCrossHalfWidth, 8);
        draw_polygon(out, poly, cam, lit(kMarking));
        break;
      default:
        break;
    }
  }
}

}  // namespace aerie::hal
