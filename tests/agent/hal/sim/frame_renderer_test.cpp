// FrameRenderer: in the caller's reaction a frame is the CameraRenderer's pixels with the mount
// and stamp filled in; on its own thread the same pixels arrive later through the executor, on
// the executor's thread, in stamp order, every frame either delivered or counted dropped, never
// during the render() call; a frame let go is rendered over, one held is not; nothing is delivered
// after the renderer is gone.
#include "agent/hal/sim/frame_renderer.hpp"

#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <thread>
#include <vector>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/realtime_executor.hpp"

namespace aerie::hal {
namespace {

using namespace std::chrono_literals;
using B = aerie_msgs::body_state_t;
using C = aerie_msgs::object_color_t;

const Time kT0 = from_utime(1'700'000'000'000'000);

CameraConfig small_camera() {
  CameraConfig c = ch1_camera();  // 752 x 480: quick to draw
  c.seed = 7;
  return c;
}

CameraMount tilted_mount() {
  CameraMount m;
  m.offset_m = {0.05, -0.02, -0.08};
  m.roll_deg = 3;
  m.pitch_deg = -5;
  return m;
}

// Frame k's job: a red disc passing under a MAV at 4 m that drifts and turns.
struct Job {
  Time stamp;
  CameraScene scene;
  Eigen::Isometry3d pose;
  double t_s = 0;
};
Job job(int k) {
  Job j;
  j.stamp = kT0 + k * 200ms;
  j.t_s = 0.2 * k;
  j.scene.bodies.push_back(
      scene_body(B::KIND_SMALL_OBJECT, C::RED, {0.1 * k, 0.2, 0.05}, 0, SceneSizes{}));
  j.pose = camera_pose({0.05 * k, 0, 4},
                       Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ())),
                       tilted_mount());
  return j;
}

cv::Mat pixels(const CameraFrame& f) {
  return {f.intrinsics.height, f.intrinsics.width, CV_8UC3,
          const_cast<std::uint8_t*>(f.bgr->data())};
}

TEST(FrameRenderer, InTheCallerAFrameIsTheRenderersPixelsWithMountAndStamp) {
  LockstepExecutor ex{kT0};
  std::vector<CameraFrame> got;
  FrameRenderer r(ex, small_camera(), tilted_mount(), RenderThreading::kCaller,
                  [&](const CameraFrame& f) { got.push_back(f); });
  const CameraRenderer direct(small_camera());
  for (int k = 0; k < 3; ++k) {
    const Job j = job(k);
    r.render(j.stamp, j.scene, j.pose, j.t_s);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(k + 1));  // delivered in the call
    const CameraFrame& f = got.back();
    EXPECT_EQ(f.stamp, j.stamp);
    EXPECT_EQ(f.intrinsics.width, 752);
    EXPECT_EQ(f.intrinsics.height, 480);
    cv::Mat expected;
    direct.render(j.scene, j.pose, j.t_s, expected);
    EXPECT_EQ(cv::norm(pixels(f), expected, cv::NORM_INF), 0.0) << k;
    const Eigen::Isometry3d mount = body_from_camera(tilted_mount());
    EXPECT_TRUE(f.body_from_camera.isApprox(Eigen::Quaterniond(mount.linear())));
    EXPECT_TRUE(f.camera_in_body.isApprox(mount.translation()));
  }
  EXPECT_EQ(r.stats().frames, 3u);
  EXPECT_EQ(r.stats().dropped, 0u);
  EXPECT_GT(r.stats().setup_s, 0.0);
  EXPECT_GT(r.stats().render_s, 0.0);
  EXPECT_GE(r.stats().render_s, r.stats().render_max_s);
}

// A receiver that lets each frame go gets the next one in the same pixels, rendered over
// completely; a frame still held is never drawn over.
TEST(FrameRenderer, AFrameLetGoIsRenderedOverAndAFrameHeldIsNot) {
  LockstepExecutor ex{kT0};
  std::optional<CameraFrame> newest;
  FrameRenderer r(ex, small_camera(), tilted_mount(), RenderThreading::kCaller,
                  [&](const CameraFrame& f) { newest = f; });
  const CameraRenderer direct(small_camera());
  const auto expected = [&](int k) {
    const Job j = job(k);
    cv::Mat e;
    direct.render(j.scene, j.pose, j.t_s, e);
    return e;
  };
  const auto render = [&](int k) {
    const Job j = job(k);
    r.render(j.stamp, j.scene, j.pose, j.t_s);
  };
  render(0);
  const std::uint8_t* first = newest->bgr->data();
  newest.reset();  // let go: the next frame reuses the pixels
  render(1);
  EXPECT_EQ(newest->bgr->data(), first);
  EXPECT_EQ(cv::norm(pixels(*newest), expected(1), cv::NORM_INF), 0.0);
  const CameraFrame held = *newest;  // held: the next frame gets new pixels
  render(2);
  EXPECT_NE(newest->bgr->data(), held.bgr->data());
  EXPECT_EQ(cv::norm(pixels(held), expected(1), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(pixels(*newest), expected(2), cv::NORM_INF), 0.0);
}

TEST(FrameRenderer, OnItsOwnThreadTheSameFramesComeBackThroughTheExecutor) {
  constexpr int kFrames = 12;
  RealtimeExecutor ex;
  const std::thread::id executor_thread = std::this_thread::get_id();
  std::vector<CameraFrame> got;
  bool on_executor = true, during_render = false;
  bool rendering = false;
  FrameRenderer r(ex, small_camera(), tilted_mount(), RenderThreading::kOwnThread,
                  [&](const CameraFrame& f) {
                    on_executor = on_executor && std::this_thread::get_id() == executor_thread;
                    during_render = during_render || rendering;
                    got.push_back(f);
                  });
  // Three jobs per reaction, four reactions: the renderer is busy with the first while the others
  // come, so some wait (and the older waiting ones are dropped).
  int next = 0;
  TimerHandle feed = ex.every(5ms, [&] {
    for (int i = 0; i < 3 && next < kFrames; ++i, ++next) {
      const Job j = job(next);
      rendering = true;
      r.render(j.stamp, j.scene, j.pose, j.t_s);
      rendering = false;
    }
  });
  TimerHandle watch = ex.every(5ms, [&] {
    if (next == kFrames && got.size() + r.stats().dropped == kFrames) ex.stop();
  });
  ex.run_for(30s);
  ASSERT_EQ(next, kFrames);
  ASSERT_EQ(got.size() + r.stats().dropped, static_cast<std::size_t>(kFrames))
      << got.size() << " delivered, " << r.stats().dropped << " dropped";
  EXPECT_EQ(r.stats().frames, got.size());
  EXPECT_TRUE(on_executor);
  EXPECT_FALSE(during_render);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back().stamp, job(kFrames - 1).stamp);  // the newest job is never the one dropped
  const CameraRenderer direct(small_camera());
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(got[i].stamp, got[i - 1].stamp);
    }
    const int k = static_cast<int>((got[i].stamp - kT0) / 200ms);
    const Job j = job(k);
    cv::Mat expected;
    direct.render(j.scene, j.pose, j.t_s, expected);
    EXPECT_EQ(cv::norm(pixels(got[i]), expected, cv::NORM_INF), 0.0) << k;
  }
  std::printf("  %zu of %d frames delivered, %llu dropped\n", got.size(), kFrames,
              static_cast<unsigned long long>(r.stats().dropped));
}

TEST(FrameRenderer, NothingIsDeliveredAfterTheRendererIsGone) {
  RealtimeExecutor ex;
  int delivered = 0;
  {
    FrameRenderer r(ex, small_camera(), {}, RenderThreading::kOwnThread,
                    [&](const CameraFrame&) { ++delivered; });
    const Job j = job(0);
    r.render(j.stamp, j.scene, j.pose, j.t_s);
  }  // waits for the frame in progress; its delivery, if posted, finds no renderer
  ex.run_for(100ms);
  EXPECT_EQ(delivered, 0);
}

}  // namespace
}  // namespace aerie::hal
