// The platform detectors on fisheye frames rendered by the simulator, with ground truth: nadir and
// tilted views from 1.5 to 12 m over the deck, partial views at the image edge, motion blur,
// sensor noise and lighting changes; empty ground. Precision over every detection, recall per
// detector, and that no false detection passes with the track prior (what the tracker is fed).
#include "agent/landing/platform_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <random>

#include "agent/landing/track.hpp"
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

// [m] A detection this close to the deck centre lies on the deck: it is the platform (with the
// reprojection error of the pose's errors, which grows with the range).
constexpr double kHit = 0.75;

TEST(PlatformDetector, FindsTheCentredDeckAtEveryHeight) {
  const auto cfg = camera_config();
  const hal::CameraRenderer cam(cfg);
  PlatformDetector det(model(cfg), DetectorConfig{});
  for (double h : {1.5, 2.0, 3.0, 4.5, 6.0, 8.0, 10.0, 12.0}) {
    Shot s;
    s.height_m = h;
    const auto r = test::render(cam, s);
    const auto d = det.detect(r.image, r.world_from_camera, test::kDeckHeight);
    ASSERT_FALSE(d.empty()) << "height " << h;
    EXPECT_LT((d[0].position - s.deck).norm(), 0.1) << "height " << h;
    EXPECT_LT((d[0].pixel - *r.truth_pixel).norm(), 3.0) << "height " << h;
    std::printf("h %.1f: %zu detections, best %s %.2f at %.3f m, %zu segments, level %d\n", h,
                d.size(), std::string(name_of(d[0].detector)).c_str(), d[0].score,
                (d[0].position - s.deck).norm(), det.trace().segments.size(), det.trace().level);
  }
}

TEST(PlatformDetector, EmptyGroundGivesNothing) {
  const auto cfg = camera_config();
  const hal::CameraRenderer cam(cfg);
  PlatformDetector det(model(cfg), DetectorConfig{});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-40, 40), h(1.5, 12);
  int detections = 0;
  for (int i = 0; i < 60; ++i) {
    Shot s;
    s.platform = false;
    s.deck = {u(rng), u(rng) / 2};
    s.height_m = h(rng);
    s.t_s = i;
    const auto r = test::render(cam, s);
    detections +=
        static_cast<int>(det.detect(r.image, r.world_from_camera, test::kDeckHeight).size());
  }
  EXPECT_EQ(detections, 0);
}

// The sweep: decks on the track, cameras 1.5-12 m over them with the deck anywhere in the image
// (up to 68 deg off the axis: partial views at the edges), tilts up to 15 deg, every heading;
// a third of the frames motion-blurred, a third noisy, all under changing light, contrast and
// gamma. The detector gets the pose with the estimator's errors (0.5 deg attitude, 2 % height).
struct Sweep {
  int frames = 0, visible = 0, detections = 0, false_detections = 0;
  int quad_hits = 0, cross_hits = 0, any_hits = 0;
  int tracker_false = 0;  // false detections that pass the track prior
  std::vector<double> errors;
};

Sweep sweep(int n, std::uint64_t seed) {
  const auto cfg = camera_config();
  const hal::CameraRenderer cam(cfg);
  PlatformDetector det(model(cfg), DetectorConfig{});
  const Track track = Track::figure_eight({});
  TrackPrior prior;
  prior.track = &track;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  Sweep w;
  for (int i = 0; i < n; ++i) {
    Shot s;
    s.height_m = 1.5 + 10.5 * u(rng);
    s.deck = track.position(track.length() * u(rng), 0.5 * g(rng));
    s.deck_heading = 2 * std::numbers::pi * u(rng);
    const double off_axis = 68.0 * std::numbers::pi / 180 * std::sqrt(u(rng));
    const double az = 2 * std::numbers::pi * u(rng);
    s.offset = s.height_m * std::tan(off_axis) * Eigen::Vector2d(std::cos(az), std::sin(az));
    s.roll = 0.26 * (2 * u(rng) - 1);
    s.pitch = 0.26 * (2 * u(rng) - 1);
    s.yaw = 2 * std::numbers::pi * u(rng);
    s.t_s = 100 * u(rng);
    const int kind = i % 3;
    if (kind == 1) {
      s.blur_px = 3 + 8 * u(rng);
      s.blur_angle = std::numbers::pi * u(rng);
    }
    if (kind == 2) s.noise_std = 3 + 6 * u(rng);
    s.contrast = 0.5 + 0.8 * u(rng);
    s.brightness = 30 * (2 * u(rng) - 1);
    s.gamma = 0.6 + 1.0 * u(rng);
    const auto r = test::render(cam, s, seed * 1000 + static_cast<std::uint64_t>(i));
    // The estimator's view of the pose: attitude and height errors.
    Eigen::Isometry3d est = r.world_from_camera;
    est.linear() = Eigen::AngleAxisd(0.009 * g(rng), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                   Eigen::AngleAxisd(0.009 * g(rng), Eigen::Vector3d::UnitY()).toRotationMatrix() *
                   est.linear();
    est.translation().z() = test::kDeckHeight + s.height_m * (1 + 0.02 * g(rng));
    ++w.frames;
    const bool visible = r.truth_pixel.has_value();
    w.visible += visible ? 1 : 0;
    bool quad = false, cross = false;
    for (const auto& d : det.detect(r.image, est, test::kDeckHeight)) {
      ++w.detections;
      const double e = (d.position - s.deck).norm();
      if (e > kHit) {
        ++w.false_detections;
        continue;
      }
      w.errors.push_back(e);
      (d.detector == DetectorKind::kQuad ? quad : cross) = true;
    }
    for (const auto& d : det.detect(r.image, est, test::kDeckHeight, prior))
      if ((d.position - s.deck).norm() > kHit) ++w.tracker_false;
    if (visible) {
      w.quad_hits += quad ? 1 : 0;
      w.cross_hits += cross ? 1 : 0;
      w.any_hits += quad || cross ? 1 : 0;
    }
  }
  return w;
}

TEST(PlatformDetector, SweepPrecisionAndRecall) {
  const Sweep w = sweep(300, 11);
  const double precision =
      w.detections > 0 ? 1.0 - static_cast<double>(w.false_detections) / w.detections : 1.0;
  std::vector<double> e = w.errors;
  std::sort(e.begin(), e.end());
  std::printf(
      "%d frames, deck centre in view in %d: %d detections, %d false (precision %.4f); recall "
      "quad %.3f, cross %.3f, either %.3f; false detections past the track prior %d; position "
      "error median %.3f m, p95 %.3f m\n",
      w.frames, w.visible, w.detections, w.false_detections, precision,
      static_cast<double>(w.quad_hits) / w.visible, static_cast<double>(w.cross_hits) / w.visible,
      static_cast<double>(w.any_hits) / w.visible, w.tracker_false,
      e.empty() ? -1 : e[e.size() / 2], e.empty() ? -1 : e[e.size() * 95 / 100]);
  EXPECT_GE(precision, 0.99);
  EXPECT_EQ(w.tracker_false, 0);
  EXPECT_GT(static_cast<double>(w.any_hits) / w.visible, 0.5);
}

}  // namespace
}  // namespace aerie::landing
