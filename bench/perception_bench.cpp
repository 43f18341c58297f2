// Object detection cost, one thread: perception::Detector at full resolution (2048 x 1536) and at
// quarter resolution (every second pixel of every second row, as while servoing) beside the plain
// OpenCV pipeline (BGR -> L*a*b*, inRange per colour, open and close, external contours) on the
// same frames: Challenge 3 scenes rendered by the simulator's camera 5 m up (discs, large objects,
// drop box), the plain pipeline at quarter resolution on the same pixels decimated beforehand
// (the decimation not timed). After the runs it prints the medians of the CPU time (the
// thread's own time: on a shared machine the wall time also counts waiting for the core) and the
// ratios plain / detector. Pin it to one core for the figures: `taskset -c 1
// build/bin/perception_bench`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "aerie_msgs/body_state_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"
#include "agent/perception/detector.hpp"

namespace aerie::perception {
namespace {

constexpr int kFrames = 8;

struct Frames {
  std::vector<cv::Mat> full, quarter;
  hal::CameraIntrinsics intrinsics;
};

using B = aerie_msgs::body_state_t;

// Frame i: the drop box, 12 discs of the four disc colours scattered over the footprint and two
// orange large objects, seen from 5 m with a small tilt and another yaw and lighting time.
hal::CameraScene scene(int i) {
  hal::CameraScene s;
  s.bodies.push_back({B::KIND_DROPBOX, 0, {-2.5, 1.5, 0}, 0.2 * i, 1.0, 0});
  for (int d = 0; d < 12; ++d) {
    const double a = 0.52 * d + 0.3 * i, r = 0.8 + 0.35 * d;
    s.bodies.push_back({B::KIND_SMALL_OBJECT,
                        static_cast<std::int8_t>(1 + d % 4),
                        {r * std::cos(a), 0.7 * r * std::sin(a), 0},
                        0,
                        0.2,
                        0});
  }
  s.bodies.push_back({B::KIND_LARGE_OBJECT, 5, {1.5, -2.0, 0}, 0.4 * i, 2.0, 0.15});
  s.bodies.push_back({B::KIND_LARGE_OBJECT, 5, {-1.0, 2.6, 0}, 1.0 + 0.3 * i, 2.0, 0.15});
  return s;
}

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    const hal::CameraConfig config = hal::ch3_camera();
    out.intrinsics = config.intrinsics;
    const hal::CameraRenderer cam(config);
    for (int i = 0; i < kFrames; ++i) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(0.8 * i, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
      cv::Mat img, quarter;
      cam.render(scene(i), hal::nadir_camera_pose({0.1 * i, -0.05 * i, 5.0}, q), 5.0 * i, img);
      cv::resize(img, quarter, {img.cols / 2, img.rows / 2}, 0, 0, cv::INTER_NEAREST);
      out.full.push_back(std::move(img));
      out.quarter.push_back(std::move(quarter));
    }
    return out;
  }();
  return f;
}

// The plain pipeline with the same boxes, in OpenCV's 8-bit L*a*b* (L * 255 / 100, a + 128,
// b + 128).
std::size_t plain_pipeline(const cv::Mat& bgr, const PerceptionConfig& config) {
  thread_local cv::Mat lab, mask;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  std::size_t found = 0;
  for (const LabBox* box : {&config.colours.red, &config.colours.green, &config.colours.blue,
                            &config.colours.yellow, &config.colours.orange}) {
    cv::inRange(lab, cv::Scalar(box->l.lo * 2.55, box->a.lo + 128, box->b.lo + 128),
                cv::Scalar(box->l.hi * 2.55, box->a.hi + 128, box->b.hi + 128), mask);
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    found += contours.size();
  }
  return found;
}

void run_detector(benchmark::State& state, Resolution resolution) {
  cv::setNumThreads(1);
  const Frames& f = frames();
  const Detector detector({}, f.intrinsics);
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    const auto dets = detector.detect(f.full[i++ % kFrames], 5.0, resolution);
    found += dets.size();
    benchmark::DoNotOptimize(dets.data());
  }
  state.counters["objects_per_frame"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}

void run_plain(benchmark::State& state, bool quarter) {
  cv::setNumThreads(1);
  const Frames& f = frames();
  const PerceptionConfig config;
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    found += plain_pipeline((quarter ? f.quarter : f.full)[i++ % kFrames], config);
  }
  state.counters["contours_per_frame"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}

void BM_DetectorFull(benchmark::State& s) { run_detector(s, Resolution::kFull); }
void BM_DetectorQuarter(benchmark::State& s) { run_detector(s, Resolution::kQuarter); }
void BM_PlainFull(benchmark::State& s) { run_plain(s, false); }
void BM_PlainQuarter(benchmark::State& s) { run_plain(s, true); }
BENCHMARK(BM_DetectorFull)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainFull)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DetectorQuarter)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainQuarter)->Unit(benchmark::kMillisecond);

// The console output, plus each benchmark's median (or its only run) kept for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
        medians_[name] = r.GetAdjustedCPUTime();
      else if (r.run_type == Run::RT_Iteration && !medians_.count(name + "#agg"))
        single_[name] = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double time(const std::string& name) const {
    const auto m = medians_.find(name);
    if (m != medians_.end()) return m->second;
    const auto s = single_.find(name);
    return s != single_.end() ? s->second : 0;
  }

 private:
  std::map<std::string, double> medians_, single_;
};

}  // namespace
}  // namespace aerie::perception

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  aerie::perception::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double df = reporter.time("BM_DetectorFull"), pf = reporter.time("BM_PlainFull");
  const double dq = reporter.time("BM_DetectorQuarter"), pq = reporter.time("BM_PlainQuarter");
  if (df > 0 && pf > 0)
    std::printf(
        "CPU time medians. full 2048 x 1536: detector %.3f ms, plain OpenCV %.3f ms, plain / "
        "detector %.1fx\n",
        df, pf, pf / df);
  if (dq > 0 && pq > 0)
    std::printf(
        "CPU time medians. quarter 1024 x 768: detector %.3f ms, plain OpenCV %.3f ms, plain / "
        "detector "
        "%.1fx\n",
        dq, pq, pq / dq);
  benchmark::Shutdown();
  return 0;
}
