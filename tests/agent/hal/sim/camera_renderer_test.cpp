// Nadir camera renderer: projection of a disc against the pinhole model, cv::projectPoints
// (radial k1, k2) and cv::fisheye::projectPoints (equidistant); true colours under neutral
// lighting; seeded determinism; the platform's circle and cross.
#include "agent/hal/sim/camera_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "protocol/lockstep_executor.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace aerie::hal {
namespace {

using sim::MavStart;
using sim::ObjectState;
using sim::Scenario;
using sim::scene_from_world;
using sim::SimHal;
using sim::World;

using B = aerie_msgs::body_state_t;
using C = aerie_msgs::object_color_t;

// Centroid of the pixels within `tol` of `bgr` (false if fewer than `min_px`).
bool centroid(const cv::Mat& img, cv::Vec3b bgr, cv::Point2d& c, int tol = 2, int min_px = 20) {
  cv::Mat mask;
  const cv::Scalar lo(bgr[0] - tol, bgr[1] - tol, bgr[2] - tol);
  const cv::Scalar hi(bgr[0] + tol, bgr[1] + tol, bgr[2] + tol);
  cv::inRange(img, lo, hi, mask);
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 < min_px) return false;
  c = {m.m10 / m.m00, m.m01 / m.m00};
  return true;
}

CameraConfig neutral(CameraConfig c) {
  c.lighting_variation = false;
  return c;
}

CameraScene one_disc(const Eigen::Vector3d& p, std::int8_t color = C::RED) {
  CameraScene s;
  s.bodies.push_back({B::KIND_SMALL_OBJECT, color, p, 0, 0.2, 0});
  return s;
}

// A camera 6 m up, yawed and slightly tilted.
Eigen::Isometry3d test_pose(double z = 6.0) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()));
  return nadir_camera_pose({10.0, -4.0, z}, q);
}

// cv::projectPoints / cv::fisheye::projectPoints of one enu point.
cv::Point2d opencv_projection(const CameraConfig& cfg, const Eigen::Isometry3d& world_from_camera,
                              const Eigen::Vector3d& p) {
  const auto& k = cfg.intrinsics;
  const Eigen::Isometry3d cam = world_from_camera.inverse();
  cv::Mat r, rvec, tvec;
  cv::eigen2cv(Eigen::Matrix3d(cam.linear()), r);
  cv::Rodrigues(r, rvec);
  cv::eigen2cv(Eigen::Vector3d(cam.translation()), tvec);
  const cv::Matx33d kk(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<cv::Point3d> obj{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> img;
  if (k.model == hal::CameraIntrinsics::Model::kEquidistant)
    cv::fisheye::projectPoints(obj, img, rvec, tvec, kk, cv::Vec4d(0, 0, 0, 0));
  else
    cv::projectPoints(obj, rvec, tvec, kk, cv::Vec4d(k.k1, k.k2, 0, 0), img);
  return img[0];
}

TEST(Camera, DiscProjectsToPinholePixelWithin1px) {
  CameraConfig cfg = neutral(ch3_camera());
  cfg.intrinsics.k1 = cfg.intrinsics.k2 = 0;
  const CameraRenderer cam(cfg);
  const auto pose = test_pose();
  const auto& k = cfg.intrinsics;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(10.5, -3.0, 0.05), Eigen::Vector3d(8, -6, 0.05),
                                   Eigen::Vector3d(13, -2, 0.05)}) {
    cv::Mat img;
    cam.render(one_disc(p), pose, 0, img);
    const Eigen::Vector3d pc = pose.inverse() * p;
    const cv::Point2d expect(k.fx * pc.x() / pc.z() + k.cx, k.fy * pc.y() / pc.z() + k.cy);
    cv::Point2d got;
    ASSERT_TRUE(centroid(img, CameraRenderer::true_color(C::RED), got)) << p.transpose();
    EXPECT_LT(cv::norm(got - expect), 1.0) << got << " vs " << expect;
  }
}

TEST(Camera, DistortedDiscMatchesProjectPointsWithin1px) {
  const CameraConfig cfg = neutral(ch3_camera());
  const CameraRenderer cam(cfg);
  const auto pose = test_pose();
  int seen = 0;
  for (double e = 5; e <= 15; e += 2.5)
    for (double n = -9; n <= 1; n += 2.5) {
      const Eigen::Vector3d p(e, n, 0.05);
      const cv::Point2d expect = opencv_projection(cfg, pose, p);
      if (expect.x < 20 || expect.y < 20 || expect.x > 2028 || expect.y > 1516) continue;
      cv::Mat img;
      cam.render(one_disc(p, C::BLUE), pose, 0, img);
      cv::Point2d got;
      ASSERT_TRUE(centroid(img, CameraRenderer::true_color(C::BLUE), got)) << p.transpose();
      EXPECT_LT(cv::norm(got - expect), 1.0) << p.transpose() << ": " << got << " vs " << expect;
      ++seen;
    }
  EXPECT_GE(seen, 10);  // including ones near the corners, where the distortion is largest
}

TEST(Camera, FisheyeDiscMatchesFisheyeProjectPointsWithin1px) {
  const CameraConfig cfg = neutral(ch1_camera());
  const CameraRenderer cam(cfg);
  const auto pose = test_pose(3.0);
  int seen = 0;
  for (double e = 6; e <= 14; e += 2)
    for (double n = -8; n <= 0; n += 2) {
      const Eigen::Vector3d p(e, n, 0.05);
      const cv::Point2d expect = opencv_projection(cfg, pose, p);
      if (expect.x < 10 || expect.y < 10 || expect.x > 742 || expect.y > 470) continue;
      cv::Mat img;
      cam.render(one_disc(p, C::GREEN), pose, 0, img);
      cv::Point2d got;
      ASSERT_TRUE(centroid(img, CameraRenderer::true_color(C::GREEN), got, 2, 4)) << p.transpose();
      EXPECT_LT(cv::norm(got - expect), 1.0) << p.transpose() << ": " << got << " vs " << expect;
      ++seen;
    }
  EXPECT_GE(seen, 8);
}

TEST(Camera, TrueColoursUnderNeutralLighting) {
  const CameraRenderer cam(neutral(ch3_camera()));
  const auto pose = nadir_camera_pose({0, 0, 5}, Eigen::Quaterniond::Identity());
  CameraScene s;
  const std::int8_t colors[] = {C::RED, C::GREEN, C::BLUE, C::YELLOW};
  for (int i = 0; i < 4; ++i)
    s.bodies.push_back({B::KIND_SMALL_OBJECT, colors[i], {-1.5 + i, 1.0, 0.05}, 0, 0.2, 0});
  s.bodies.push_back({B::KIND_LARGE_OBJECT, C::ORANGE, {0, -1.0, 0.075}, 0.3, 2.0, 0.15});
  cv::Mat img;
  cam.render(s, pose, 123.0, img);
  for (const SceneBody& b : s.bodies) {
    cv::Point2d px;
    ASSERT_TRUE(cam.project(pose.inverse() * b.position, px));
    EXPECT_EQ(img.at<cv::Vec3b>(cv::Point(px)), CameraRenderer::true_color(b.color))
        << int(b.color);
  }
}

TEST(Camera, LightingVariesSlowlyAndScalesColours) {
  const CameraRenderer cam(ch3_camera());
  EXPECT_NE(cam.gains(0), cam.gains(30));
  EXPECT_LT(cv::norm(cam.gains(0) - cam.gains(0.02)), 1e-3);  // one 50 Hz frame apart
  const auto pose = nadir_camera_pose({0, 0, 5}, Eigen::Quaterniond::Identity());
  cv::Mat img;
  cam.render(one_disc({0, 0, 0.05}), pose, 30, img);
  const cv::Vec3b got = img.at<cv::Vec3b>(767, 1023);
  const cv::Vec3d g = cam.gains(30);
  const cv::Vec3b red = CameraRenderer::true_color(C::RED);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], red[c] * g[c], 1.0);
}

TEST(Camera, DeterministicForASeed) {
  const auto pose = test_pose();
  CameraScene s = one_disc({10, -4, 0.05});
  s.bodies.push_back({B::KIND_DROPBOX, 0, {11, -5, 0}, 0, 1.0, 0});
  cv::Mat a, b, c;
  CameraRenderer(ch3_camera()).render(s, pose, 7.5, a);
  CameraRenderer(ch3_camera()).render(s, pose, 7.5, b);
  CameraConfig other = ch3_camera();
  other.seed = 2;
  CameraRenderer(other).render(s, pose, 7.5, c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1) / static_cast<double>(a.total()), 5.0);
  // The ground is textured (not flat).
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_GT(stddev[1], 5.0);
}

TEST(Camera, PlatformCircleAndCrossVisible) {
  const CameraConfig cfg = neutral(ch1_camera());
  const CameraRenderer cam(cfg);
  const double heading = 0.4;
  CameraScene s;
  s.bodies.push_back({B::KIND_PLATFORM, 0, {20, 5, 1.5}, heading, 1.5, 0});
  const auto pose = nadir_camera_pose({20.1, 5.05, 3.5}, Eigen::Quaterniond::Identity());
  cv::Mat img;
  cam.render(s, pose, 0, img);
  const Eigen::Isometry3d w2c = pose.inverse();
  const Eigen::Vector3d ax(std::cos(heading), std::sin(heading), 0), ay(-ax.y(), ax.x(), 0);
  const Eigen::Vector3d c(20, 5, 1.5);
  auto pixel = [&](const Eigen::Vector3d& p) {
    cv::Point2d px;
    EXPECT_TRUE(cam.project(w2c * p, px));
    return img.at<cv::Vec3b>(
        cv::Point(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y))));
  };
  const cv::Vec3b white(235, 235, 235), deck(70, 70, 70);
  // Cross: the centre and along both bars; ring at r = 0.55; deck between the bars and corners.
  for (const double d : {0.0, 0.2, 0.4, -0.3}) {
    EXPECT_EQ(pixel(c + d * ax), white) << d;
    EXPECT_EQ(pixel(c + d * ay), white) << d;
  }
  for (double a = 0.3; a < 6.2; a += 0.8)
    EXPECT_EQ(pixel(c + 0.55 * (std::cos(a) * ax + std::sin(a) * ay)), white) << a;
  EXPECT_EQ(pixel(c + 0.25 * (ax + ay)), deck);
  EXPECT_EQ(pixel(c + 0.7 * (ax - ay)), deck);
  // The cross's white area is of the expected size: two 1.2 m x 0.15 m bars minus the overlap
  // plus the ring, in pixels at the deck's distance (fisheye centre, r ~ f theta ~ f x / z).
  cv::Mat mask;
  cv::inRange(img, cv::Scalar(white), cv::Scalar(white), mask);
  const double px_per_m = cfg.intrinsics.fx / 2.0;
  const double area_m2 =
      2 * 1.2 * 0.15 - 0.15 * 0.15 + M_PI * (0.6 * 0.6 - 0.5 * 0.5) - 4 * 0.1 * 0.15;
  EXPECT_NEAR(cv::countNonZero(mask) / (px_per_m * px_per_m), area_m2, 0.25 * area_m2);
}

TEST(Camera, SceneFromWorldHasEveryChallenge3Object) {
  Scenario sc;
  sc.mavs = {MavStart{1, {0, 0, 0}, 0}};
  const World w(sc);
  const CameraScene s = scene_from_world(w);
  EXPECT_EQ(s.bodies.size(), w.objects().size());
}

TEST(Camera, SimHalDeliversFramesAtItsRate) {
  Scenario sc;
  sc.objects.enabled = false;
  sc.mavs = {MavStart{1, {0, 0, 0}, 0}};
  LockstepExecutor ex;
  World world(sc);  // not stepped: the MAV stays where it is put
  world.mavs()[0].position = {2, 1, 5};
  world.mavs()[0].yaw = 0.5;
  ObjectState red;
  red.kind = B::KIND_SMALL_OBJECT;
  red.color = C::RED;
  red.position = {2.4, 0.8, 0.05};
  world.objects().push_back(red);
  SimHal hal(world, ex, 1);
  CameraConfig cfg = neutral(ch3_camera());
  hal.enable_camera(cfg, 5);
  std::vector<hal::CameraFrame> frames;
  hal.on_camera([&](const hal::CameraFrame& f) { frames.push_back(f); });
  ex.run_for(from_seconds(1.0));
  ASSERT_EQ(frames.size(), 5U);
  EXPECT_EQ(frames[1].stamp - frames[0].stamp, std::chrono::milliseconds(200));
  const hal::CameraFrame& f = frames.back();
  ASSERT_EQ(f.bgr->size(), 2048U * 1536U * 3U);
  // The mounting maps the optical axis to body -z; the disc is where the model puts it.
  EXPECT_LT((f.body_from_camera * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(),
            1e-12);
  const CameraRenderer cam(cfg);
  const auto& m = world.mavs()[0];
  cv::Point2d px;
  ASSERT_TRUE(
      cam.project(nadir_camera_pose(m.position, m.orientation()).inverse() * red.position, px));
  const cv::Mat img(1536, 2048, CV_8UC3, const_cast<std::uint8_t*>(f.bgr->data()));
  cv::Point2d got;
  ASSERT_TRUE(centroid(img, CameraRenderer::true_color(C::RED), got));
  EXPECT_LT(cv::norm(got - px), 1.0);
}

TEST(Camera, SimHalFollowsTheScenarioMount) {
  Scenario sc;
  sc.objects.enabled = false;
  sc.mavs = {MavStart{1, {0, 0, 0}, 0}};
  LockstepExecutor ex;
  World world(sc);
  world.mavs()[0].position = {0, 0, 5};
  ObjectState red;
  red.kind = B::KIND_SMALL_OBJECT;
  red.color = C::RED;
  red.position = {1.5, 0.3, 0.05};  // ahead: where a camera pitched forward looks
  world.objects().push_back(red);
  SimHal hal(world, ex, 1);
  CameraParams p = CameraParams::ch3();
  p.lighting_variation = false;
  p.rate_hz = 2;
  p.mount.offset_m = {0.1, 0, -0.1};
  p.mount.pitch_deg = -20;  // about body y (left): the optical axis tilts toward body +x
  hal.enable_camera(p);
  std::vector<hal::CameraFrame> frames;
  hal.on_camera([&](const hal::CameraFrame& f) { frames.push_back(f); });
  ex.run_for(from_seconds(1.0));
  ASSERT_EQ(frames.size(), 2U);
  const hal::CameraFrame& f = frames.back();
  EXPECT_EQ(f.camera_in_body, p.mount.offset_m);
  const Eigen::Vector3d axis = f.body_from_camera * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.x(), std::sin(20 * M_PI / 180), 1e-12);  // forward part of the optical axis
  EXPECT_NEAR(axis.z(), -std::cos(20 * M_PI / 180), 1e-12);
  const auto& m = world.mavs()[0];
  const CameraRenderer cam(camera_config(p, 1));
  cv::Point2d px;
  ASSERT_TRUE(
      cam.project(camera_pose(m.position, m.orientation(), p.mount).inverse() * red.position, px));
  const cv::Mat img(1536, 2048, CV_8UC3, const_cast<std::uint8_t*>(f.bgr->data()));
  cv::Point2d got;
  ASSERT_TRUE(centroid(img, CameraRenderer::true_color(C::RED), got));
  EXPECT_LT(cv::norm(got - px), 1.0);
  // Nadir would put it 1.5 m ahead at 5 m: well above the centre; pitched, nearer it.
  EXPECT_GT(got.y, 767.5 - 1024 * 1.5 / 5.0 + 50);
}

// With AERIE_CAMERA_DUMP=<dir>: example frames (Challenge 3 over the first object of the seeded
// world, Challenge 1 over the platform) as PNG, for looking at.
TEST(Camera, ExampleFrames) {
  const char* dir = std::getenv("AERIE_CAMERA_DUMP");
  if (dir == nullptr) GTEST_SKIP() << "set AERIE_CAMERA_DUMP to write example frames";
  Scenario sc;
  sc.mavs = {MavStart{1, {0, 0, 0}, 0}};
  const World w(sc);
  const CameraScene s = scene_from_world(w);
  cv::Mat img;
  for (const SceneBody& b : s.bodies) {
    if (b.kind == B::KIND_DROPBOX) continue;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
    CameraRenderer(ch3_camera())
        .render(s, nadir_camera_pose(b.position + Eigen::Vector3d(1, 0.5, 5), q), 10, img);
    cv::imwrite(std::string(dir) + "/ch3_" + std::to_string(int(b.kind)) + ".png", img);
  }
  CameraScene p;
  p.bodies.push_back({B::KIND_PLATFORM, 0, {20, 5, 1.5}, 0.4, 1.5, 0});
  CameraRenderer(ch1_camera())
      .render(p, nadir_camera_pose({20.3, 5.2, 3.5}, Eigen::Quaterniond::Identity()), 0, img);
  cv::imwrite(std::string(dir) + "/ch1_platform.png", img);
  CameraRenderer(ch1_camera())
      .render(p,
              nadir_camera_pose({22, 5, 11.5}, Eigen::Quaterniond(Eigen::AngleAxisd(
                                                   0.4, Eigen::Vector3d::UnitX()))),
              0, img);
  cv::imwrite(std::string(dir) + "/ch1_high_tilted.png", img);
}

}  // namespace
}  // namespace aerie::hal
