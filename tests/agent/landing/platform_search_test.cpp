// The active search on the figure eight: where it hovers for a platform the tracker has seen
// driving, for the prior from the take-off point, that it keeps its point, that the negative
// information moves it on, and its refusals.
#include "agent/landing/platform_search.hpp"

#include <gtest/gtest.h>

#include "agent/hal/sim/camera_renderer.hpp"

namespace aerie::landing {
namespace {

constexpr double kDt = 0.02;

Eigen::Matrix3d mount() {
  Eigen::Matrix3d r;
  r << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  return r;
}

CameraModel camera() {
  const hal::CameraConfig c = hal::ch1_camera();
  return {c.intrinsics, c.max_view_angle_rad};
}

TEST(PlatformSearch, HoversWhereTheSeenPlatformComes) {
  const Track track = Track::figure_eight({});
  PlatformFilter f(track, FilterConfig{}, 5);
  const double v = 15 / 3.6;
  // Seen for a second driving from s = 100 m along increasing arc length, then lost 2 s.
  for (int k = 0; k < 50; ++k) {
    f.predict(kDt);
    f.update(track.point(100 + v * kDt * (k + 1)));
  }
  for (int k = 0; k < 100; ++k) f.predict(kDt);
  const double now_s = 100 + v * 3;
  const CameraModel cam = camera();
  const NadirFootprint fp(cam, mount(), 6, 0, FootprintConfig{});
  PlatformSearch search(track, SearchConfig{});
  const Eigen::Vector2d mav = track.point(now_s + 15) + Eigen::Vector2d(0, 10);
  const SearchPoint& p = search.choose(f, mav, Eigen::Vector2d::Zero(), fp);
  EXPECT_GT(p.mass, 0.5);
  // The platform reaches the hover point's footprint within the window after the MAV does.
  bool met = false;
  for (double t = p.arrival_s; t <= p.arrival_s + search.config().window_s; t += 0.1)
    met = met || fp.contains(track.point(now_s + v * t) - p.xy);
  EXPECT_TRUE(met);
  // Asked again at once: the same point.
  const Eigen::Vector2d first = p.xy;
  EXPECT_EQ(search.choose(f, mav, Eigen::Vector2d::Zero(), fp).xy, first);
}

TEST(PlatformSearch, TheMassSeenEmptyNoLongerCounts) {
  const Track track = Track::figure_eight({});
  PlatformFilter f(track, FilterConfig{}, 6);
  const CameraModel cam = camera();
  const NadirFootprint fp(cam, mount(), 6, 0, FootprintConfig{});
  PlatformSearch search(track, SearchConfig{});
  const Eigen::Vector2d mav(0, -28);
  const SearchPoint first = search.choose(f, mav, Eigen::Vector2d::Zero(), fp);
  EXPECT_GT(first.score, 0);
  EXPECT_LT(first.arrival_s, 10);  // somewhere near: the prior is uniform
  // Arrived there, 40 frames see nothing: the mass in view is gone, the mass driving in later
  // is not (the crossing's, two straights both ways, keeps coming).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = mount();
  pose.translation() = Eigen::Vector3d(first.xy.x(), first.xy.y(), 7.5);
  const DetectionFootprint seen(cam, pose, 1.5, FootprintConfig{});
  for (int k = 0; k < 40; ++k) f.unseen(seen, 0.3);
  const SearchPoint there = search.choose(f, first.xy, Eigen::Vector2d::Zero(), fp);
  EXPECT_LT(there.mass, 0.8 * first.mass) << "the mass in view is gone";
  EXPECT_GT(there.mass, 0.3 * first.mass) << "the mass driving in is not";
}

TEST(PlatformSearch, RefusesBadConfigurations) {
  const Track track = Track::figure_eight({});
  SearchConfig c;
  c.window_s = 0;
  EXPECT_THROW(PlatformSearch(track, c), std::invalid_argument);
  c = {};
  c.switch_ratio = 0.5;
  EXPECT_THROW(PlatformSearch(track, c), std::invalid_argument);
  c = {};
  c.samples = 0;
  EXPECT_THROW(PlatformSearch(track, c), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::landing
