// Nadir camera rendering cost, single thread: one 2048 x 1536 pinhole frame (Challenge 3: ground,
// lighting, the drop box, 16 discs and 3 large objects, all in view of a camera 5 m up, tilted
// 0.1 rad) and one 752 x 480 fisheye frame (Challenge 1: camera 2 m over the platform deck).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "aerie_msgs/body_state_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"

namespace aerie::hal {
namespace {

using B = aerie_msgs::body_state_t;

// A scene with the Challenge 3 object mix around (0, 0), all inside the footprint.
CameraScene ch3_scene() {
  CameraScene s;
  s.bodies.push_back({B::KIND_DROPBOX, 0, {0, 0, 0}, 0, 1.0, 0});
  for (int i = 0; i < 16; ++i) {
    const double a = 0.39 * i;
    s.bodies.push_back({B::KIND_SMALL_OBJECT,
                        static_cast<std::int8_t>(1 + i % 4),
                        {1.5 * std::cos(a) * (1 + i / 8), 1.5 * std::sin(a), 0.05},
                        0,
                        0.2,
                        0});
  }
  for (int i = 0; i < 3; ++i)
    s.bodies.push_back(
        {B::KIND_LARGE_OBJECT, 5, {-2.0 + 2.0 * i, -2.5, 0.075}, 0.5 * i, 2.0, 0.15});
  return s;
}

void BM_Ch3Frame(benchmark::State& state) {
  cv::setNumThreads(1);
  const CameraRenderer cam(ch3_camera());
  const CameraScene scene = ch3_scene();
  const auto pose = nadir_camera_pose(
      {0.3, 0.2, 5.0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())));
  cv::Mat out;
  double t = 0;
  for (auto _ : state) {
    cam.render(scene, pose, t, out);
    t += 0.2;
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_Ch3Frame)->Unit(benchmark::kMillisecond);

void BM_Ch1Frame(benchmark::State& state) {
  cv::setNumThreads(1);
  const CameraRenderer cam(ch1_camera());
  CameraScene scene;
  scene.bodies.push_back({B::KIND_PLATFORM, 0, {0, 0, 1.5}, 0.3, 1.5, 0});
  const auto pose = nadir_camera_pose({0.2, -0.1, 3.5}, Eigen::Quaterniond::Identity());
  cv::Mat out;
  double t = 0;
  for (auto _ : state) {
    cam.render(scene, pose, t, out);
    t += 0.02;
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_Ch1Frame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerie::hal

BENCHMARK_MAIN();
