// The detector on rendered frames with known ground truth: small discs precision >= 0.98 and
// recall >= 0.95 at altitudes 3-8 m across the renderer's lighting and white-balance variation
// and its lens distortion, at full and quarter resolution; the same on frames unlike the
// renderer's defaults (other grounds, blur, noise, exposure and colour casts, another lens);
// the 3-D position error at 5 m near the image centre; large objects found as large.
#include "agent/perception/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "agent/hal/sim/camera_renderer.hpp"
#include "agent/perception/object_observer.hpp"
#include "tests/agent/perception/rendered_scenes.hpp"

namespace aerie::perception {
namespace {

using testing::RenderedScene;
using testing::SceneSpec;

struct Score {
  int true_positive = 0, false_positive = 0, visible = 0, found = 0;
  int large_found = 0, large_frames = 0;
  double precision() const {
    const int n = true_positive + false_positive;
    return n == 0 ? 1.0 : static_cast<double>(true_positive) / n;
  }
  double recall() const { return visible == 0 ? 1.0 : static_cast<double>(found) / visible; }
};

// Matches the small-disc detections of one frame to its truth: a detection is right when its
// centre is within a third of the disc's expected image diameter (at least 3 px) of a disc of its
// colour; a disc cut by the border may be detected or not.
void score(const RenderedScene& s, const std::vector<Detection>& dets, double fx, Score& out) {
  const double tol = std::max(3.0, fx * 0.2 / s.altitude_m / 3);
  std::vector<bool> hit(s.discs.size(), false);
  bool large = false;
  for (const Detection& d : dets) {
    if (d.object_class == ObjectClass::kLarge && d.colour == Colour::kOrange) large = true;
    if (d.object_class != ObjectClass::kSmall) continue;
    bool matched = false;
    for (std::size_t i = 0; i < s.discs.size(); ++i) {
      const auto& t = s.discs[i];
      if (static_cast<std::int8_t>(d.colour) != t.colour) continue;
      if (std::hypot(d.centre_px.x() - t.pixel.x, d.centre_px.y() - t.pixel.y) > tol) continue;
      matched = true;
      hit[i] = true;
    }
    if (matched)
      ++out.true_positive;
    else
      ++out.false_positive;
  }
  for (std::size_t i = 0; i < s.discs.size(); ++i) {
    if (!s.discs[i].fully_visible) continue;
    ++out.visible;
    if (hit[i]) ++out.found;
  }
  for (const auto& b : s.scene.bodies)
    if (b.kind == testing::B::KIND_LARGE_OBJECT) {
      ++out.large_frames;
      if (large) ++out.large_found;
    }
}

using Distort = std::function<void(cv::Mat&, const RenderedScene&, std::uint64_t)>;

// `frames` random scenes per altitude 3, 4, ..., 8 m, rendered with lighting variation (each at
// another time of the lighting cycle), through `distort`, detected at `resolution`.
Score run(const hal::CameraConfig& config, int frames, Resolution resolution,
          const Distort& distort = {}, const PerceptionConfig& params = {}) {
  const hal::CameraRenderer cam(config);
  const Detector detector(params, config.intrinsics);
  Score sc;
  std::uint64_t seed = 1000;
  for (int h = 3; h <= 8; ++h)
    for (int f = 0; f < frames; ++f, ++seed) {
      SceneSpec spec;
      spec.height_m = h;
      spec.max_tilt_rad = 0.15;
      RenderedScene s = testing::render_scene(cam, spec, seed, 7.3 * static_cast<double>(seed));
      if (distort) distort(s.bgr, s, seed);
      score(s, detector.detect(s.bgr, s.altitude_m, resolution), config.intrinsics.fx, sc);
    }
  std::printf("  precision %.4f (%d / %d)  recall %.4f (%d / %d)  large %d / %d\n", sc.precision(),
              sc.true_positive, sc.true_positive + sc.false_positive, sc.recall(), sc.found,
              sc.visible, sc.large_found, sc.large_frames);
  return sc;
}

void expect_targets(const Score& s) {
  EXPECT_GE(s.precision(), 0.98);
  EXPECT_GE(s.recall(), 0.95);
  EXPECT_GT(s.visible, 100);
}

TEST(Detector, RenderedFramesFullResolution) {
  const Score s = run(hal::ch3_camera(), 6, Resolution::kFull);
  expect_targets(s);
  EXPECT_GE(s.large_found, s.large_frames * 8 / 10);
}

TEST(Detector, RenderedFramesQuarterResolution) {
  expect_targets(run(hal::ch3_camera(), 6, Resolution::kQuarter));
}

TEST(Detector, StrongLightingAndWhiteBalanceVariation) {
  hal::CameraConfig c = hal::ch3_camera();
  c.brightness_amplitude = 0.3;
  c.white_balance_amplitude = 0.15;
  c.lighting_period_s = 13;
  expect_targets(run(c, 6, Resolution::kFull));
}

TEST(Detector, BlurAndNoise) {
  expect_targets(run(hal::ch3_camera(), 5, Resolution::kFull,
                     [](cv::Mat& img, const RenderedScene&, std::uint64_t seed) {
                       testing::blur(img, 1.5);
                       testing::add_noise(img, 8, seed);
                     }));
}

TEST(Detector, BlurAndNoiseQuarterResolution) {
  expect_targets(run(hal::ch3_camera(), 5, Resolution::kQuarter,
                     [](cv::Mat& img, const RenderedScene&, std::uint64_t seed) {
                       testing::blur(img, 2.0);
                       testing::add_noise(img, 8, seed);
                     }));
}

TEST(Detector, DarkAndBrightExposure) {
  expect_targets(run(hal::ch3_camera(), 3, Resolution::kFull,
                     [](cv::Mat& img, const RenderedScene&, std::uint64_t seed) {
                       const double g = seed % 2 == 0 ? 0.6 : 1.3;
                       testing::gains(img, g, g, g);
                     }));
}

TEST(Detector, ColourCastCorrectedByTheWhiteBalanceParameter) {
  // A camera with a strong blue cast: the operator's white balance gains undo it.
  const auto cast = [](cv::Mat& img, const RenderedScene&, std::uint64_t) {
    testing::gains(img, 1.25, 1.0, 0.8);
  };
  PerceptionConfig tuned;
  tuned.white_balance = {1 / 1.25, 1.0, 1 / 0.8};
  expect_targets(run(hal::ch3_camera(), 4, Resolution::kFull, cast, tuned));
}

TEST(Detector, OtherGrounds) {
  const hal::CameraConfig config = hal::ch3_camera();
  const hal::CameraRenderer cam(config);
  const cv::Size size(config.intrinsics.width, config.intrinsics.height);
  const cv::Mat concrete = testing::concrete_ground(size, 5);
  const cv::Mat tiles = testing::tiled_ground(size, 150);
  expect_targets(run(config, 4, Resolution::kFull,
                     [&](cv::Mat& img, const RenderedScene& s, std::uint64_t seed) {
                       cv::Mat bare;
                       cam.render({}, s.world_from_camera, 7.3 * static_cast<double>(seed), bare);
                       testing::replace_ground(img, bare, seed % 2 == 0 ? concrete : tiles);
                     }));
  // The renderer's own texture at other scales and seeds.
  hal::CameraConfig fine = config;
  fine.texture_m_per_px = 0.01;
  fine.seed = 77;
  expect_targets(run(fine, 3, Resolution::kFull));
  hal::CameraConfig coarse = config;
  coarse.texture_m_per_px = 0.12;
  coarse.seed = 78;
  expect_targets(run(coarse, 3, Resolution::kFull));
}

TEST(Detector, OtherLensDistortion) {
  hal::CameraConfig c = hal::ch3_camera();
  c.intrinsics.k1 = -0.22;
  c.intrinsics.k2 = 0.05;
  c.intrinsics.fx = c.intrinsics.fy = 900;
  expect_targets(run(c, 5, Resolution::kFull));
  hal::CameraConfig pincushion = hal::ch3_camera();
  pincushion.intrinsics.k1 = 0.05;
  pincushion.intrinsics.k2 = 0;
  expect_targets(run(pincushion, 4, Resolution::kFull));
}

// 3-D error of the two-point inverse projection at 5 m, discs within 300 px of the image centre,
// the plane normal from the true attitude.
TEST(Detector, PositionErrorAt5mNearTheCentreWithin10cm) {
  const hal::CameraConfig config = hal::ch3_camera();
  const hal::CameraRenderer cam(config);
  const Detector detector({}, config.intrinsics);
  const auto& k = config.intrinsics;
  double worst = 0, sum = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SceneSpec spec;
    spec.height_m = 5;
    spec.max_tilt_rad = 0.15;
    const RenderedScene s = testing::render_scene(cam, spec, seed, 3.1 * static_cast<double>(seed));
    const Eigen::Vector3d normal =
        s.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
    for (const Observation& o : locate(detector.detect(s.bgr, s.altitude_m), normal)) {
      if (o.detection.object_class != ObjectClass::kSmall) continue;
      for (const auto& t : s.discs) {
        if (std::hypot(t.pixel.x - k.cx, t.pixel.y - k.cy) > 300) continue;
        if (std::hypot(o.detection.centre_px.x() - t.pixel.x,
                       o.detection.centre_px.y() - t.pixel.y) > 5)
          continue;
        const double e = (o.camera_m - t.camera).norm();
        worst = std::max(worst, e);
        sum += e;
        ++n;
      }
    }
  }
  std::printf("  %d discs near the centre at 5 m: mean error %.4f m, worst %.4f m\n", n,
              sum / std::max(1, n), worst);
  EXPECT_GT(n, 15);
  EXPECT_LE(worst, 0.10);
}

TEST(Detector, RefusesAWrongImageOrAltitude) {
  const hal::CameraConfig config = hal::ch3_camera();
  const Detector detector({}, config.intrinsics);
  EXPECT_THROW(detector.detect(cv::Mat(100, 100, CV_8UC3), 5), std::invalid_argument);
  EXPECT_THROW(detector.detect(cv::Mat(1536, 2048, CV_8UC1), 5), std::invalid_argument);
  EXPECT_THROW(detector.detect(cv::Mat(1536, 2048, CV_8UC3, cv::Scalar(0, 0, 0)), 0),
               std::invalid_argument);
  EXPECT_TRUE(detector.detect(cv::Mat(1536, 2048, CV_8UC3, cv::Scalar(90, 110, 100)), 5).empty());
}

}  // namespace
}  // namespace aerie::perception
