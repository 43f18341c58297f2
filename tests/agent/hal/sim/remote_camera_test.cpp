// The camera of a multi-process run, in one process: a world flown through a SimHal renders its
// camera directly, and a RemoteCamera renders the same MAV's view from the ground truth the
// WorldPublisher puts on the bus. Frames at the same stamps agree: identical on the truth grid,
// a disc on the same pixel within 1 px off it (interpolated poses).
#include "agent/hal/sim/remote_camera.hpp"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/sim_clock_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "sim/pilot.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace aerie::hal {
namespace {

using sim::MavStart;
using sim::ObjectState;
using sim::Pilot;
using sim::Scenario;
using sim::SimHal;
using sim::World;
using sim::WorldPublisher;

// The simulator's signer (its simulation key), as aerie-sim signs its clock.
const Signer& sim_signer() {
  static const Signer s(aerie_msgs::header_t::SIMULATOR,
                        simulation_key(aerie_msgs::header_t::SIMULATOR));
  return s;
}

using namespace std::chrono_literals;
using B = aerie_msgs::body_state_t;
using C = aerie_msgs::object_color_t;

const Time kT0 = from_utime(1'700'000'000'000'000);

bool centroid(const cv::Mat& img, cv::Vec3b bgr, cv::Point2d& c, int tol) {
  cv::Mat mask;
  cv::inRange(img, cv::Scalar(bgr[0] - tol, bgr[1] - tol, bgr[2] - tol),
              cv::Scalar(bgr[0] + tol, bgr[1] + tol, bgr[2] + tol), mask);
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 < 20) return false;
  c = {m.m10 / m.m00, m.m01 / m.m00};
  return true;
}

cv::Mat view(const hal::CameraFrame& f) {
  return {f.intrinsics.height, f.intrinsics.width, CV_8UC3,
          const_cast<std::uint8_t*>(f.bgr->data())};
}

struct Twin {
  explicit Twin(const CameraParams& params) {
    Scenario s;
    s.seed = 11;
    s.objects.enabled = false;
    s.mavs = {MavStart{1, {0, 0, 0}, 0}};
    s.wind.gust_std_mps = 0.5;  // a tilting, moving MAV
    s.camera = params;
    scenario = s;
    world = std::make_unique<World>(s);
    // A static red disc under the hover point and a yellow one driving past it.
    ObjectState red;
    red.id = 100;
    red.kind = B::KIND_SMALL_OBJECT;
    red.color = C::RED;
    red.position = {0.8, 0.4, 0.05};
    world->objects().push_back(red);
    ObjectState yellow = red;
    yellow.id = 101;
    yellow.color = C::YELLOW;
    yellow.position = {-1.5, -0.5, 0.05};
    yellow.moving = true;
    yellow.speed = 1.2;
    yellow.heading = 0.3;
    world->objects().push_back(yellow);
    world->start(ex);
    direct = std::make_unique<SimHal>(*world, ex, 1);
    direct->enable_camera(scenario.camera_for(1));
    publisher = std::make_unique<WorldPublisher>(*world, bus, ex, sim_signer(), 0);
    follower = std::make_unique<SimClockExecutor>(ex, bus, simulation_roster({1}));
    remote = std::make_unique<RemoteHal>(bus, *follower, 1);
    camera = std::make_unique<RemoteCamera>(*remote, bus, *follower, scenario.cameras(),
                                            RenderThreading::kCaller);
    pilot = std::make_unique<Pilot>(*direct, std::vector<Eigen::Vector3d>{{0, 0, 5}, {0.5, 0.3, 6}},
                                    false, 1.0);
    direct->on_camera([this](const hal::CameraFrame& f) { direct_frames[f.stamp] = f; });
    remote->on_camera([this](const hal::CameraFrame& f) {
      max_delay = std::max(max_delay, follower->now() - f.stamp);
      remote_frames[f.stamp] = f;
    });
  }
  LockstepExecutor ex{kT0};
  InProcessBus bus{ex};
  Scenario scenario;
  std::unique_ptr<World> world;
  std::unique_ptr<SimHal> direct;
  std::unique_ptr<WorldPublisher> publisher;
  std::unique_ptr<SimClockExecutor> follower;
  std::unique_ptr<RemoteHal> remote;
  std::unique_ptr<RemoteCamera> camera;
  std::unique_ptr<Pilot> pilot;
  std::map<Time, hal::CameraFrame> direct_frames, remote_frames;
  Duration max_delay{};  // simulated time between a remote frame's stamp and its delivery
};

TEST(RemoteCamera, FramesOnTheTruthGridEqualSimHalFrames) {
  Twin t(CameraParams::ch3());  // 5 Hz: every frame on the 50 Hz truth grid
  t.ex.run_for(6s);
  ASSERT_GE(t.remote_frames.size(), 28u);
  EXPECT_EQ(t.camera->stats().late, 0u);
  EXPECT_EQ(t.max_delay, Duration{});  // delivered at their own time
  EXPECT_EQ(t.camera->world_start(), kT0);
  int compared = 0, with_disc = 0;
  for (const auto& [stamp, rf] : t.remote_frames) {
    EXPECT_EQ((stamp - kT0) % 200ms, Duration{}) << to_seconds(stamp - kT0);
    const auto it = t.direct_frames.find(stamp);
    ASSERT_NE(it, t.direct_frames.end()) << to_seconds(stamp - kT0);
    const cv::Mat a = view(rf), b = view(it->second);
    ASSERT_EQ(a.size(), cv::Size(2048, 1536));
    const double mean = cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3);
    EXPECT_EQ(mean, 0.0) << to_seconds(stamp - kT0);  // the same pixels
    ++compared;
    cv::Point2d pa, pb;
    const bool seen = centroid(b, CameraRenderer::true_color(C::RED), pa, 30);
    if (seen && centroid(a, CameraRenderer::true_color(C::RED), pb, 30)) {
      EXPECT_LT(cv::norm(pa - pb), 1.0);
      ++with_disc;
    }
  }
  EXPECT_GE(compared, 28);
  EXPECT_GE(with_disc, 10) << "the red disc should be in view while hovering over it";
  std::printf("  %d frames compared, %d with the disc; render %.2f ms per frame (max %.2f)\n",
              compared, with_disc,
              1e3 * t.camera->stats().render_s / static_cast<double>(t.camera->stats().frames),
              1e3 * t.camera->stats().render_max_s);
}

TEST(RemoteCamera, OffTheTruthGridInterpolatesPosesWithin1px) {
  CameraParams c = CameraParams::ch1();
  c.rate_hz = 30;  // frames between truth samples (50 Hz)
  c.lighting_variation = false;
  Twin t(c);
  t.ex.run_for(6s);
  ASSERT_GE(t.remote_frames.size(), 170u);
  EXPECT_LT(t.max_delay, 20ms);  // at most one truth period late
  int red = 0, yellow = 0, compared = 0;
  double worst = 0;
  for (const auto& [stamp, rf] : t.remote_frames) {
    const auto it = t.direct_frames.find(stamp);
    ASSERT_NE(it, t.direct_frames.end());
    ++compared;
    for (const auto color : {C::RED, C::YELLOW}) {
      cv::Point2d pa, pb;
      if (!centroid(view(it->second), CameraRenderer::true_color(color), pa, 2)) continue;
      // A sliver at the image border changes its pixel count with a sub-pixel shift: skip.
      if (pa.x < 12 || pa.y < 12 || pa.x > 740 || pa.y > 468) continue;
      ASSERT_TRUE(centroid(view(rf), CameraRenderer::true_color(color), pb, 2))
          << to_seconds(stamp - kT0) << " colour " << int(color) << " at " << pa;
      worst = std::max(worst, cv::norm(pa - pb));
      EXPECT_LT(cv::norm(pa - pb), 1.0) << to_seconds(stamp - kT0) << " colour " << int(color);
      ++(color == C::RED ? red : yellow);
    }
  }
  std::printf("  %d frames compared, red disc in %d, yellow in %d; worst centroid offset %.3f px\n",
              compared, red, yellow, worst);
  EXPECT_GE(red, 50);
  EXPECT_GE(yellow, 5);
}

TEST(RemoteCamera, ACarriedObjectLeavesTheSceneAsInSimHal) {
  Twin t(CameraParams::ch3());
  t.ex.run_for(4s);
  CameraScene scene;
  Eigen::Isometry3d pose;
  ASSERT_TRUE(t.camera->scene_at(t.follower->now(), scene, pose));
  EXPECT_EQ(scene.bodies.size(), 2u);
  t.world->objects()[0].carried_by = 1;  // the red disc, as if picked
  t.ex.run_for(1s);
  ASSERT_TRUE(t.camera->scene_at(t.follower->now(), scene, pose));
  ASSERT_EQ(scene.bodies.size(), 1u);
  EXPECT_EQ(scene.bodies[0].color, C::YELLOW);
  const auto& [stamp, rf] = *t.remote_frames.rbegin();
  cv::Point2d c;
  EXPECT_FALSE(centroid(view(rf), CameraRenderer::true_color(C::RED), c, 30));
  EXPECT_EQ(cv::norm(view(rf), view(t.direct_frames.at(stamp)), cv::NORM_INF), 0.0);
}

TEST(RemoteCamera, RefusesADisabledCameraAndDeliversNothingWithoutAHandler) {
  LockstepExecutor ex{kT0};
  InProcessBus bus{ex};
  SimClockExecutor follower(ex, bus, simulation_roster({1}));
  RemoteHal hal(bus, follower, 1);
  Scenario s;
  s.camera.enabled = false;
  EXPECT_THROW(RemoteCamera(hal, bus, follower, s.cameras(), RenderThreading::kCaller),
               std::invalid_argument);
  s.camera.enabled = true;
  s.objects.enabled = false;
  World world(s);
  world.start(ex);
  WorldPublisher pub(world, bus, ex, sim_signer(), 0);
  RemoteCamera cam(hal, bus, follower, s.cameras(), RenderThreading::kCaller);
  ex.run_for(1s);
  EXPECT_GT(cam.stats().truth_messages, 40u);
  EXPECT_EQ(cam.stats().frames, 0u);
  int frames = 0;
  hal.on_camera([&](const hal::CameraFrame&) { ++frames; });
  ex.run_for(1s);
  EXPECT_EQ(frames, 5);
}

}  // namespace
}  // namespace aerie::hal
