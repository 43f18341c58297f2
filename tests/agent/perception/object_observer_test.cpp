// The agent's entry point: a camera frame as the HAL delivers it (a tilted MAV, a camera mounted
// off the body origin and off nadir) gives every fully visible disc in enu within 0.15 m at
// 4-6 m at full resolution (0.10 m near the image centre), and within 0.10 m at 1.5-3 m at
// quarter resolution (servoing); bad frames are refused.
#include "agent/perception/object_observer.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "agent/hal/sim/camera_renderer.hpp"
#include "tests/agent/perception/rendered_scenes.hpp"

namespace aerie::perception {
namespace {

TEST(ObjectObserver, FramesFromATiltedMavGiveDiscsInEnu) {
  hal::CameraConfig config = hal::ch3_camera();
  const hal::CameraRenderer cam(config);
  hal::CameraMount mount;
  mount.offset_m = {0.12, -0.03, -0.08};
  mount.pitch_deg = -4;
  mount.roll_deg = 2;
  const Eigen::Isometry3d bc = hal::body_from_camera(mount);
  ObjectObserver observer{PerceptionConfig{}};
  const auto& k = config.intrinsics;
  for (const Resolution res : {Resolution::kFull, Resolution::kQuarter}) {
    double worst = 0, worst_centre = 0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      testing::SceneSpec spec;
      spec.height_m = res == Resolution::kFull ? 4 + static_cast<double>(seed % 3)
                                               : 1.5 + 0.5 * static_cast<double>(seed % 4);
      testing::RenderedScene s = testing::render_scene(cam, spec, seed);
      // The MAV's pose that puts the camera where the scene has it.
      const Eigen::Isometry3d wb = s.world_from_camera * bc.inverse();
      cam.render(s.scene, wb * bc, 0, s.bgr);
      hal::CameraFrame frame;
      frame.intrinsics = k;
      frame.bgr = std::make_shared<const std::vector<std::uint8_t>>(s.bgr.data,
                                                                    s.bgr.data + s.bgr.total() * 3);
      frame.body_from_camera = Eigen::Quaterniond(bc.linear());
      frame.camera_in_body = bc.translation();
      const auto obs =
          observer.observe(frame, Eigen::Quaterniond(wb.linear()), wb.translation(), 0.0, res);
      for (const auto& t : s.discs) {
        if (!t.fully_visible) continue;
        double best = 1e9;
        for (const Observation& o : obs)
          if (o.detection.object_class == ObjectClass::kSmall &&
              static_cast<std::int8_t>(o.detection.colour) == t.colour)
            best = std::min(best, (o.enu_m - t.enu).norm());
        ASSERT_LT(best, 1e9) << "disc not found, seed " << seed;
        worst = std::max(worst, best);
        if (std::hypot(t.pixel.x - k.cx, t.pixel.y - k.cy) < 300)
          worst_centre = std::max(worst_centre, best);
        ++n;
      }
    }
    std::printf("  %s: %d discs, worst enu error %.3f m (near the centre %.3f m)\n",
                std::string(name_of(res)).c_str(), n, worst, worst_centre);
    EXPECT_GT(n, 50);
    EXPECT_LT(worst, res == Resolution::kFull ? 0.15 : 0.10);
    EXPECT_LT(worst_centre, 0.10);
  }
}

TEST(ObjectObserver, RefusesBadFrames) {
  ObjectObserver observer{PerceptionConfig{}};
  hal::CameraFrame frame;
  frame.intrinsics = hal::ch3_camera().intrinsics;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_THROW(observer.observe(frame, q, {0, 0, 5}, 0, Resolution::kFull), std::invalid_argument);
  frame.bgr = std::make_shared<const std::vector<std::uint8_t>>(100, 0);
  EXPECT_THROW(observer.observe(frame, q, {0, 0, 5}, 0, Resolution::kFull), std::invalid_argument);
  frame.bgr = std::make_shared<const std::vector<std::uint8_t>>(2048 * 1536 * 3, 0);
  EXPECT_THROW(observer.observe(frame, q, {0, 0, -1}, 0, Resolution::kFull), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::perception
