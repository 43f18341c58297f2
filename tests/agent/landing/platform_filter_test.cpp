// The particle filter on a simulated platform drive: the simulator's platform on its figure eight
// at the speed schedule, detections of its deck centre with Gaussian noise at a fraction of the
// camera's frames, gaps without any; the filter runs at the camera's 50 Hz. Convergence, tracking
// error and the predicted trajectory against the truth.
#include "agent/landing/platform_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "agent/hal/sim/camera_renderer.hpp"
#include "sim/world.hpp"

namespace aerie::landing {
namespace {

constexpr double kDt = 0.02;  // [s] 50 Hz camera

struct Drive {
  double speed_kmh = 15;
  double noise_m = 0.15;                    // detection error (sigma)
  double detect_prob = 0.3;                 // share of frames with a detection
  double gap_from_s = 1e9, gap_to_s = 1e9;  // no detections in between
  double start_s = 40;                      // platform's arc length at t = 0
  double duration_s = 30;
  std::uint64_t seed = 1;
};

struct Result {
  double converged_after_s = -1;  // since the first detection
  double settled_after_s = -1;    // ... until 0.95 of the weight drives the true way
  std::vector<double> errors;     // [m] after convergence
  double predicted_1s_error = -1;
  bool converged_at_end = false;
};

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Result run(const Drive& d) {
  const Track track = Track::figure_eight({});
  const sim::FigureEight truth(20, 55);
  FilterConfig cfg;
  cfg.speed_mps = d.speed_kmh / 3.6;
  PlatformFilter f(track, cfg, d.seed);
  std::mt19937_64 rng(d.seed + 100);
  std::normal_distribution<double> noise(0, d.noise_m);
  std::bernoulli_distribution seen(d.detect_prob);
  const double v = d.speed_kmh / 3.6;
  Result r;
  double first = -1, t = 0;
  for (int k = 0; k * kDt < d.duration_s; ++k) {
    t = k * kDt;
    const Eigen::Vector2d p = truth.point(d.start_s + v * t);
    f.predict(kDt);
    if (seen(rng) && !(t >= d.gap_from_s && t < d.gap_to_s)) {
      f.update(p + Eigen::Vector2d(noise(rng), noise(rng)));
      if (first < 0) first = t;
    }
    const PlatformEstimate e = f.estimate();
    if (e.converged && r.converged_after_s < 0 && first >= 0) r.converged_after_s = t - first;
    if (r.converged_after_s >= 0) r.errors.push_back((e.position - p).norm());
    double forward = 0;
    for (const Particle& q : f.particles()) forward += q.dir > 0 ? q.weight : 0;
    if (first >= 0 && r.settled_after_s < 0 && forward >= 0.95) r.settled_after_s = t - first;
    r.converged_at_end = e.converged;
  }
  const auto traj = f.predict_trajectory(1.0, 0.1, 100, 1.5);
  r.predicted_1s_error =
      (traj.back().position.head<2>() - truth.point(d.start_s + v * (t + 1.0))).norm();
  return r;
}

TEST(PlatformFilter, ConvergesAndTracksAt15Kmh) {
  std::vector<double> conv, settled, med, p95;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Drive d;
    d.seed = seed;
    d.start_s = 23.0 * static_cast<double>(seed);
    const Result r = run(d);
    ASSERT_GE(r.converged_after_s, 0) << "seed " << seed;
    EXPECT_LT(r.converged_after_s, 2.0) << "seed " << seed;
    EXPECT_TRUE(r.converged_at_end) << "seed " << seed;
    std::vector<double> e = r.errors;
    std::sort(e.begin(), e.end());
    conv.push_back(r.converged_after_s);
    ASSERT_GE(r.settled_after_s, 0) << "seed " << seed;
    EXPECT_LT(r.settled_after_s, 3.0) << "seed " << seed;
    settled.push_back(r.settled_after_s);
    med.push_back(median(e));
    p95.push_back(e[e.size() * 95 / 100]);
    EXPECT_LT(median(e), 0.3) << "seed " << seed;
    EXPECT_LT(r.predicted_1s_error, 0.5) << "seed " << seed;
  }
  std::printf(
      "15 km/h, sigma 0.15 m, 30 %% of frames, 10 drives: converged after the first detection "
      "median %.2f s (max %.2f s), direction settled median %.2f s (max %.2f s); tracking error "
      "median %.3f m, p95 %.3f m\n",
      median(conv), *std::max_element(conv.begin(), conv.end()), median(settled),
      *std::max_element(settled.begin(), settled.end()), median(med), median(p95));
}

TEST(PlatformFilter, CoastsThroughAGapAndRecovers) {
  Drive d;
  d.gap_from_s = 10;
  d.gap_to_s = 14;  // 4 s without detections: 16.7 m driven
  const Result r = run(d);
  ASSERT_GE(r.converged_after_s, 0);
  EXPECT_TRUE(r.converged_at_end);
  EXPECT_LT(r.errors.back(), 0.3);
}

TEST(PlatformFilter, AWrongSpeedIsCorrectedByTheDetections) {
  const Track track = Track::figure_eight({});
  const sim::FigureEight truth(20, 55);
  FilterConfig cfg;
  cfg.speed_mps = 15 / 3.6;  // the platform drives at 10 km/h
  PlatformFilter f(track, cfg, 4);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 0.15);
  double err = 0;
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector2d p = truth.point(100 + 10 / 3.6 * k * kDt);
    f.predict(kDt);
    if (k % 5 == 0) f.update(p + Eigen::Vector2d(noise(rng), noise(rng)));
    err = (f.estimate().position - p).norm();
  }
  EXPECT_LT(err, 0.5);
}

TEST(PlatformFilter, OneDetectionSplitsIntoTwoDirections) {
  const Track track = Track::figure_eight({});
  PlatformFilter f(track, {}, 2);
  const Eigen::Vector2d z = track.point(60);
  f.update(z);
  for (int k = 0; k < 50; ++k) f.predict(kDt);  // 1 s, no detection
  double forward = 0, backward = 0;
  for (const Particle& p : f.particles()) (p.dir > 0 ? forward : backward) += p.weight;
  EXPECT_GT(forward, 0.25);
  EXPECT_GT(backward, 0.25);
  EXPECT_FALSE(f.estimate().converged);  // two groups ~8 m apart
}

TEST(PlatformFilter, RefusesBadConfigurations) {
  const Track track = Track::figure_eight({});
  FilterConfig c;
  c.particles = 0;
  EXPECT_THROW(PlatformFilter(track, c, 1), std::invalid_argument);
  c = {};
  c.measurement_sigma_m = 0;
  EXPECT_THROW(PlatformFilter(track, c, 1), std::invalid_argument);
}

TEST(PlatformFilter, CovarianceShrinksFromThePriorToTheDetections) {
  const Track track = Track::figure_eight({});
  PlatformFilter f(track, FilterConfig{}, 3);
  const Eigen::Matrix2d prior = f.estimate().covariance;
  EXPECT_GT(prior.trace(), 100);  // spread over the whole eight
  const double v = 15 / 3.6;
  for (int k = 0; k < 100; ++k) {
    f.predict(0.02);
    f.update(track.point(30 + v * 0.02 * (k + 1)));
  }
  const PlatformEstimate e = f.estimate();
  EXPECT_LT(e.covariance.trace(), 0.2);
  EXPECT_NEAR(e.covariance(0, 1), e.covariance(1, 0), 1e-12);
  EXPECT_GE(e.covariance.determinant(), 0);
}

// A level camera 6 m over the deck plane above track point s = 60 m: the simulator's fisheye.
DetectionFootprint footprint_over(const CameraModel& cam, const Eigen::Vector2d& xy) {
  Eigen::Matrix3d mount;
  mount << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = mount;
  pose.translation() = Eigen::Vector3d(xy.x(), xy.y(), 7.5);
  return DetectionFootprint(cam, pose, 1.5, FootprintConfig{});
}

TEST(PlatformFilter, UnseenFramesMoveTheWeightOutOfTheFootprint) {
  const Track track = Track::figure_eight({});
  PlatformFilter f(track, FilterConfig{}, 4);
  const hal::CameraConfig cc = hal::ch1_camera();
  const CameraModel cam(cc.intrinsics, cc.max_view_angle_rad);
  const DetectionFootprint fp = footprint_over(cam, track.point(60));
  const auto weight_inside = [&] {
    double w = 0;
    for (const Particle& p : f.particles())
      if (fp.contains(track.position(p.s, p.d))) w += p.weight;
    return w;
  };
  const double before = weight_inside();
  EXPECT_GT(before, 0.02);  // some 10 m of the 266 m lap
  const double first = f.unseen(fp, 0.3);
  EXPECT_NEAR(first, before, 1e-9);
  for (int k = 0; k < 20; ++k) f.unseen(fp, 0.3);
  EXPECT_LT(weight_inside(), 1e-3);
  double sum = 0;
  for (const Particle& p : f.particles()) sum += p.weight;
  EXPECT_NEAR(sum, 1, 1e-9);
  EXPECT_FALSE(f.estimate().converged);
  // The deck found there after all: a detection no particle explains reseeds them.
  for (int k = 0; k < 25; ++k) {
    f.predict(kDt);
    f.update(track.point(60 + 15 / 3.6 * kDt * (k + 1)));
  }
  EXPECT_TRUE(f.estimate().converged);
  EXPECT_LT((f.estimate().position - track.point(60 + 15 / 3.6 * kDt * 25)).norm(), 0.5);
  EXPECT_THROW(f.unseen(fp, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::landing
