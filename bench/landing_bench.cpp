// Challenge 1 perception and tracking cost on one core, each beside a straightforward baseline in
// the same run:
//   * the detectors (EDLines segments, reprojection, merging, quad and cross detectors, outlier
//     rejection) on one 752 x 480 fisheye frame while following (camera 2 m over the deck, the
//     tracker's prediction 0.3 m off with a 1 m radius: region of interest and pyramid level),
//     and while searching (10 m up, no prior: the whole frame at its pyramid level); baseline:
//     EdgeDrawing (edges and lines) over the whole frame at full resolution;
//   * one particle filter step with 2500 particles (process model, measurement update,
//     resampling when due, estimate); baseline: the paper's process model, which maps each
//     particle's position to its nearest track point with a KD-tree (nanoflann) query first;
//   * the nearest-track-point lookup itself for 2500 positions: the precomputed grid against the
//     KD-tree over the same samples;
//   * one replan of the interception planner while following (the filter's 8 s prediction of the
//     converged track, then Dijkstra over the graph of primitives with the recursive feasibility
//     tests); baseline: the same graph enumerated with every primitive checked by dense sampling
//     (every 2 ms: thrust, tilt, body rates, speed, altitude).
// Run pinned: taskset -c 1 build/bin/landing_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_drawing.hpp>
#include <random>

#include "aerie_msgs/body_state_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"
#include "agent/landing/interception_planner.hpp"
#include "agent/landing/platform_detector.hpp"
#include "agent/landing/platform_filter.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {
namespace {

constexpr double kDeckZ = 1.5;

struct Frame {
  cv::Mat image;
  Eigen::Isometry3d pose;
};

// The platform at (3, -2) heading 0.4 rad, the camera `height` over the deck and `offset` from it.
Frame frame(double height, const Eigen::Vector2d& offset) {
  cv::setNumThreads(1);
  const hal::CameraRenderer cam(hal::ch1_camera());
  hal::CameraScene scene;
  scene.bodies.push_back(
      {aerie_msgs::body_state_t::KIND_PLATFORM, 0, {3, -2, kDeckZ}, 0.4, 1.5, 0});
  Frame f;
  f.pose =
      hal::nadir_camera_pose({3 + offset.x(), -2 + offset.y(), kDeckZ + height},
                             Eigen::Quaterniond(Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitX())));
  cam.render(scene, f.pose, 7.0, f.image);
  return f;
}

PlatformDetector detector() {
  const auto c = hal::ch1_camera();
  return {CameraModel(c.intrinsics, c.max_view_angle_rad), DetectorConfig{}};
}

void BM_DetectorsFollowing(benchmark::State& state) {
  const Frame f = frame(2.0, {0.4, -0.3});
  PlatformDetector det = detector();
  TrackPrior prior;
  prior.predicted = Eigen::Vector2d(3.3, -2.2);
  prior.predicted_radius_m = 1.0;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto d = det.detect(f.image, f.pose, kDeckZ, prior);
    found += d.size();
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["detections"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
  state.counters["roi_px"] = det.trace().roi.area();
  state.counters["level"] = det.trace().level;
}
BENCHMARK(BM_DetectorsFollowing)->Unit(benchmark::kMillisecond);

void BM_DetectorsSearching(benchmark::State& state) {
  const Frame f = frame(8.5, {2.0, 1.0});
  PlatformDetector det = detector();
  std::size_t found = 0;
  for (auto _ : state) {
    const auto d = det.detect(f.image, f.pose, kDeckZ);
    found += d.size();
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["detections"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
  state.counters["level"] = det.trace().level;
}
BENCHMARK(BM_DetectorsSearching)->Unit(benchmark::kMillisecond);

// Baseline: EDLines over the whole frame at full resolution.
void BM_EdgeDrawingWholeFrame(benchmark::State& state) {
  const Frame f = frame(2.0, {0.4, -0.3});
  auto ed = cv::ximgproc::createEdgeDrawing();
  cv::Mat grey;
  std::vector<cv::Vec4f> lines;
  for (auto _ : state) {
    cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
    ed->detectEdges(grey);
    ed->detectLines(lines);
    benchmark::DoNotOptimize(lines.data());
  }
  state.counters["segments"] = static_cast<double>(lines.size());
}
BENCHMARK(BM_EdgeDrawingWholeFrame)->Unit(benchmark::kMillisecond);

// --- tracking --------------------------------------------------------------------------------

const Track& track() {
  static const Track t = Track::figure_eight({});
  return t;
}

// nanoflann's view of the track's samples.
struct Samples {
  const std::vector<Eigen::Vector2d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return pts[i][static_cast<int>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Samples>, Samples, 2>;

std::size_t kd_nearest(const KdTree& tree, const Eigen::Vector2d& q) {
  std::size_t idx = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double> result(1);
  result.init(&idx, &d2);
  const double query[2] = {q.x(), q.y()};
  tree.findNeighbors(result, query, nanoflann::SearchParams());
  return idx;
}

// Converged filter (detections of a platform driving at 15 km/h), then a step per iteration:
// predict 20 ms, update with a detection.
void BM_FilterStep(benchmark::State& state) {
  PlatformFilter f(track(), FilterConfig{}, 1);
  const double v = 15 / 3.6;
  double s = 50;
  for (int k = 0; k < 100; ++k, s += v * 0.02) {
    f.predict(0.02);
    f.update(track().point(s));
  }
  for (auto _ : state) {
    f.predict(0.02);
    f.update(track().point(s));
    benchmark::DoNotOptimize(f.estimate());
    s += v * 0.02;
  }
  state.counters["particles"] = static_cast<double>(f.particles().size());
}
BENCHMARK(BM_FilterStep)->Unit(benchmark::kMicrosecond);

// The step's parts, for the breakdown.
void BM_FilterPredict(benchmark::State& state) {
  PlatformFilter f(track(), FilterConfig{}, 1);
  for (auto _ : state) f.predict(0.02);
}
BENCHMARK(BM_FilterPredict)->Unit(benchmark::kMicrosecond);

void BM_FilterUpdateEstimate(benchmark::State& state) {
  PlatformFilter f(track(), FilterConfig{}, 1);
  FilterConfig c;
  c.resample_below = 0;  // weights only
  PlatformFilter g(track(), c, 1);
  for (auto _ : state) {
    g.update(track().point(50));
    benchmark::DoNotOptimize(g.estimate());
  }
}
BENCHMARK(BM_FilterUpdateEstimate)->Unit(benchmark::kMicrosecond);

// Baseline: the paper's (x, y) particles, each mapped to its nearest track sample by a KD-tree
// query, displaced along the track with the same noise, weighted, resampled (systematic).
void BM_FilterStepKdTree(benchmark::State& state) {
  const Track& t = track();
  const Samples samples{t.samples()};
  KdTree tree(2, samples, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const std::size_t n = 2500;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nv(0, 0.05), nphi(0, 0.08), start(0, 0.3);
  std::vector<Eigen::Vector2d> pos(n), next(n);
  std::vector<double> w(n, 1.0 / n);
  const double v = 15 / 3.6, dt = 0.02, step = t.sample_step();
  double s = 50;
  for (auto& p : pos) p = t.point(s) + Eigen::Vector2d(start(rng), start(rng));
  for (auto _ : state) {
    s += v * dt;
    const Eigen::Vector2d z = t.point(s);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = kd_nearest(tree, pos[i]);
      const double sk = static_cast<double>(k) * step;
      const double ds = (v + nv(rng)) * dt;
      const Eigen::Vector2d move = t.point(sk + ds) - t.point(sk);
      const Eigen::Rotation2Dd steer(nphi(rng));
      pos[i] += steer * move;
      w[i] *= std::exp(-0.5 * (pos[i] - z).squaredNorm() / 0.09);
      sum += w[i];
    }
    double sum2 = 0;
    for (double& x : w) {
      x /= sum;
      sum2 += x * x;
    }
    if (1.0 / sum2 < 0.5 * n) {
      std::uniform_real_distribution<double> u0(0, 1.0 / n);
      double u = u0(rng), c = w[0];
      std::size_t i = 0;
      for (std::size_t j = 0; j < n; ++j, u += 1.0 / n) {
        while (u > c && i + 1 < n) c += w[++i];
        next[j] = pos[i];
      }
      pos.swap(next);
      std::fill(w.begin(), w.end(), 1.0 / n);
    }
    benchmark::DoNotOptimize(pos.data());
  }
}
BENCHMARK(BM_FilterStepKdTree)->Unit(benchmark::kMicrosecond);

std::vector<Eigen::Vector2d> queries() {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> along(0, track().length()), across(-2, 2);
  std::vector<Eigen::Vector2d> q(2500);
  for (auto& p : q) p = track().position(along(rng), across(rng));
  return q;
}

void BM_Nearest2500Grid(benchmark::State& state) {
  const auto q = queries();
  for (auto _ : state)
    for (const auto& p : q) benchmark::DoNotOptimize(track().nearest(p));
}
BENCHMARK(BM_Nearest2500Grid)->Unit(benchmark::kMicrosecond);

void BM_Nearest2500KdTree(benchmark::State& state) {
  const auto q = queries();
  const Samples samples{track().samples()};
  KdTree tree(2, samples, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  for (auto _ : state)
    for (const auto& p : q) benchmark::DoNotOptimize(kd_nearest(tree, p));
}
BENCHMARK(BM_Nearest2500KdTree)->Unit(benchmark::kMicrosecond);

// --- planning --------------------------------------------------------------------------------

// A converged filter on the deck driving at 15 km/h, the MAV 10 m up and 8 m beside it (the
// moment the search turns into following: the planner's largest problem).
struct ReplanSetup {
  PlatformFilter filter{track(), FilterConfig{}, 1};
  PlanRequest request;
  ReplanSetup() {
    const double v = 15 / 3.6;
    double s = 50;
    for (int k = 0; k < 100; ++k, s += v * 0.02) {
      filter.predict(0.02);
      filter.update(track().point(s));
    }
    const PlatformEstimate e = filter.estimate();
    request.mode = PlannerMode::kFollow;
    request.mav.position = {e.position.x() - 8, e.position.y() + 2, 10};
    request.platform_position = e.position;
    request.platform_velocity = e.velocity;
    request.deck_z_m = kDeckZ;
  }
};

std::vector<PredictedPoint> predict(const PlatformFilter& f) {
  return f.predict_trajectory(8, 0.1, 100, kDeckZ);
}

void BM_Replan(benchmark::State& state) {
  ReplanSetup setup;
  const InterceptionPlanner planner;
  Plan last;
  for (auto _ : state) {
    const auto future = predict(setup.filter);
    setup.request.platform = future;
    last = planner.plan(setup.request);
    benchmark::DoNotOptimize(last);
  }
  state.counters["feasible"] = last.feasible;
  state.counters["intercept_s"] = last.intercept_s;
  state.counters["edges"] = last.edges_evaluated;
}
BENCHMARK(BM_Replan)->Unit(benchmark::kMicrosecond);

// Baseline feasibility: every 2 ms along the primitive.
bool sampled_feasible(const MotionPrimitive& m, const InputLimits& l, const StateLimits& s,
                      bool state_too) {
  const int n = static_cast<int>(std::ceil(m.duration() / 0.002));
  for (int k = 0; k <= n; ++k) {
    const double t = m.duration() * k / n;
    const Eigen::Vector3d f = m.acceleration(t) + Eigen::Vector3d(0, 0, 9.81);
    const double fn = f.norm();
    if (fn < l.thrust_min_mps2 || fn > l.thrust_max_mps2) return false;
    if (std::atan2(f.head<2>().norm(), f.z()) > l.tilt_max_rad) return false;
    if (m.jerk(t).norm() > l.body_rate_max_rps * fn) return false;
    if (state_too &&
        (m.velocity(t).norm() > s.speed_max_mps || m.position(t).z() < s.altitude_min_m))
      return false;
  }
  return true;
}

void BM_ReplanSampledBaseline(benchmark::State& state) {
  ReplanSetup setup;
  const InterceptionPlanner planner;
  const PlannerConfig& c = planner.config();
  double best_t = 0;
  for (auto _ : state) {
    const auto future = predict(setup.filter);
    setup.request.platform = future;
    const auto nodes = planner.targets(setup.request);
    StateLimits limits;
    limits.speed_max_mps = c.speed_max_mps;
    limits.altitude_min_m = setup.request.deck_z_m + c.clearance_m;
    // Ride-along costs from each node to the last, then every interception.
    std::vector<double> suffix(nodes.size() + 1, 0);
    for (std::size_t k = nodes.size() - 1; k-- > 0;) {
      const double dt = nodes[k + 1].first - nodes[k].first;
      const MotionPrimitive m(nodes[k].second, nodes[k + 1].second, dt);
      suffix[k] = suffix[k + 1] + m.cost() * dt +
                  (sampled_feasible(m, c.input, limits, false) ? 0.0 : c.infeasible_cost);
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const double t = nodes[k].first;
      const MotionPrimitive m(setup.request.mav, nodes[k].second, t);
      if (!sampled_feasible(m, c.input, limits, true)) continue;
      const double cost = m.cost() * t + c.time_weight * t + suffix[k];
      if (cost < best) {
        best = cost;
        best_t = t;
      }
    }
    benchmark::DoNotOptimize(best);
  }
  state.counters["intercept_s"] = best_t;
}
BENCHMARK(BM_ReplanSampledBaseline)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace aerie::landing

BENCHMARK_MAIN();
