// The detection footprint against the detector on the simulator's rendered frames: a deck the
// footprint holds is found in most frames (the negative information's premise), and the
// footprint's geometry (range, off-axis angle, the image's border, the height).
#include "agent/landing/detection_footprint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "agent/landing/deck_plane.hpp"
#include "agent/landing/platform_detector.hpp"
#include "tests/agent/landing/rendered_frames.hpp"

namespace aerie::landing {
namespace {

using test::Shot;

hal::CameraConfig camera_config() {
  hal::CameraConfig c = hal::ch1_camera();
  c.lighting_variation = true;
  c.brightness_amplitude = 0.35;
  c.white_balance_amplitude = 0.15;
  c.lighting_period_s = 20;
  return c;
}

CameraModel model(const hal::CameraConfig& c) { return {c.intrinsics, c.max_view_angle_rad}; }

// The camera mounting of the simulator's MAV (camera x = -body y, y = -body x, z down).
Eigen::Matrix3d mount() {
  Eigen::Matrix3d r;
  r << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  return r;
}

Eigen::Isometry3d level_pose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * mount();
  t.translation() = p;
  return t;
}

TEST(DetectionFootprint, Geometry) {
  const auto cfg = camera_config();
  const CameraModel cam = model(cfg);
  FootprintConfig fc;
  fc.max_range_m = 9;
  fc.max_off_axis_deg = 50;
  fc.edge_margin_px = 30;
  const DetectionFootprint f(cam, level_pose({0, 0, 7.5}, 0), 1.5, fc);
  EXPECT_TRUE(f.contains({0, 0}));
  EXPECT_NEAR(f.reach_m(), std::sqrt(81.0 - 36.0), 1e-9);
  // At yaw 0 the image's 480 px side runs along body x (east), its 752 px side north.
  EXPECT_TRUE(f.contains({3, 0}));
  EXPECT_FALSE(f.contains({5, 0}));    // 40 deg off axis: past the short half (41 deg) less 30 px
  EXPECT_TRUE(f.contains({0, 6}));     // along the long side: in the image, in range
  EXPECT_FALSE(f.contains({0, 7.5}));  // 51 deg off axis: beyond the limit
  // Too low over the deck, or above the range.
  EXPECT_FALSE(DetectionFootprint(cam, level_pose({0, 0, 2.2}, 0), 1.5, fc).contains({0, 0}));
  EXPECT_FALSE(DetectionFootprint(cam, level_pose({0, 0, 11}, 0), 1.5, fc).contains({0, 0}));
  // The nadir grid is the same test.
  const NadirFootprint n(cam, mount(), 6.0, 0.4, fc, 0.25);
  const DetectionFootprint g(cam, level_pose({0, 0, 7.5}, 0.4), 1.5, fc);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-9, 9);
  int agree = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector2d q(u(rng), u(rng));
    agree += n.contains(q) == g.contains(q) ? 1 : 0;
  }
  EXPECT_GE(agree, 390);  // cells at the border differ
  EXPECT_GT(n.area_m2(), 40.0);
  EXPECT_THROW(
      DetectionFootprint(cam, level_pose({0, 0, 5}, 0), 1.5, FootprintConfig{-1, 55, 1, 30}),
      std::invalid_argument);
}

// Decks at random over a hovering camera (level within 3 deg, every yaw, 3-10 m over the deck),
// the whole frame searched as in the search: inside the default footprint most frames find the
// deck; the table shows the detector's recall by height and distance, inside and outside.
TEST(DetectionFootprint, DetectorFindsTheDeckInside) {
  const auto cfg = camera_config();
  const hal::CameraRenderer renderer(cfg);
  const CameraModel cam = model(cfg);
  PlatformDetector det(cam, DetectorConfig{});
  const FootprintConfig fc;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> h(3, 10), off(-14, 14),
      angle(-std::numbers::pi, std::numbers::pi), tilt(-0.05, 0.05);
  int inside = 0, inside_found = 0, outside = 0, outside_found = 0;
  constexpr int kH = 4, kR = 5;
  int seen[kH][kR] = {}, found[kH][kR] = {};
  for (int i = 0; i < 400; ++i) {
    Shot s;
    s.height_m = h(rng);
    s.offset = {off(rng), off(rng) * 0.6};
    s.deck_heading = angle(rng);
    s.yaw = angle(rng);
    s.roll = tilt(rng);
    s.pitch = tilt(rng);
    s.t_s = i * 0.37;
    const auto r = test::render(renderer, s);
    const DetectionFootprint f(cam, r.world_from_camera, test::kDeckHeight, fc);
    const auto d = det.detect(r.image, r.world_from_camera, test::kDeckHeight);
    bool hit = false;
    for (const PlatformDetection& x : d) hit = hit || (x.position - s.deck).norm() < 0.75;
    const bool in = f.contains(s.deck);
    (in ? inside : outside) += 1;
    (in ? inside_found : outside_found) += hit ? 1 : 0;
    const int hi = std::min(kH - 1, static_cast<int>((s.height_m - 3) / 2));
    const int ri = std::min(kR - 1, static_cast<int>(s.offset.norm() / 3));
    ++seen[hi][ri];
    found[hi][ri] += hit ? 1 : 0;
  }
  std::printf(
      "recall by height over the deck (rows, 2 m bins from 3 m) and distance (3 m bins):\n");
  for (int a = 0; a < kH; ++a) {
    std::printf("  %4.0f m:", 3.0 + 2 * a);
    for (int b = 0; b < kR; ++b) std::printf("  %2d/%2d", found[a][b], seen[a][b]);
    std::printf("\n");
  }
  std::printf("inside the footprint %d/%d found, outside %d/%d\n", inside_found, inside,
              outside_found, outside);
  ASSERT_GT(inside, 80);
  EXPECT_GE(inside_found, 0.9 * inside);
}

}  // namespace
}  // namespace aerie::landing
