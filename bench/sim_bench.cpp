// Real-time factor of the lockstep simulator: a Challenge 3 world (20 objects, wind and gusts)
// with 3 MAVs flying waypoints through their HALs, every sensor on (IMU 200 Hz, VIO 30 Hz,
// GNSS 10 Hz with the base's RTCM, lidar, battery, gripper), ground truth and clock published
// on an in-process bus; cameras off (second argument 0) or each MAV rendering its 2048 x 1536 nadir
// frame at 5 Hz (1). `x_realtime` is simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "sim/pilot.hpp"
#include "sim/rtcm_base.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace {

// The simulator's signer of a simulated run (the world's clock and truth are signed).
const aerie::Signer& simulator_signer() {
  static const aerie::Signer s(aerie_msgs::header_t::SIMULATOR,
                               aerie::simulation_key(aerie_msgs::header_t::SIMULATOR));
  return s;
}

using namespace aerie;
using namespace aerie::sim;
using namespace aerie::hal;

void BM_LockstepCh3ThreeMavs(benchmark::State& state) {
  const double sim_seconds = 60;
  const bool with_bus = state.range(0) != 0;
  const bool cameras = state.range(1) != 0;  // each MAV renders a full 2048 x 1536 frame at 5 Hz
  cv::setNumThreads(1);
  const Scenario s = Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  const CameraRenderer camera(ch3_camera());
  cv::Mat frame;
  std::uint64_t frames = 0;
  for (auto _ : state) {
    LockstepExecutor ex;
    InProcessBus bus(ex);
    World world(s);
    world.start(ex);
    std::unique_ptr<WorldPublisher> pub;
    if (with_bus) pub = std::make_unique<WorldPublisher>(world, bus, ex, simulator_signer(), 0);
    RtcmBase base(s.base.position, s.base.station_id, 5, 1, 7);
    std::vector<std::unique_ptr<SimHal>> hals;
    std::vector<std::unique_ptr<Pilot>> pilots;
    std::uint64_t imu = 0;
    for (const MavStart& m : s.mavs) {
      hals.push_back(std::make_unique<SimHal>(world, ex, m.id));
      hals.back()->on_imu([&imu](const hal::ImuSample&) { ++imu; });
      hals.back()->on_gnss([](const hal::GnssFix&) {});
      hals.back()->on_range([](const hal::RangeSample&) {});
      hals.back()->on_battery([](const hal::BatterySample&) {});
      hals.back()->on_gripper([](const hal::GripperState&) {});
    }
    base.on_frame([&](std::span<const std::uint8_t> f) {
      for (auto& h : hals) h->send_rtcm(f);
    });
    base.start(ex);
    for (std::size_t i = 0; i < hals.size(); ++i) {
      const Eigen::Vector3d p = s.mavs[i].position;
      const double alt = 4 + static_cast<double>(i);
      pilots.push_back(
          std::make_unique<Pilot>(*hals[i],
                                  std::vector<Eigen::Vector3d>{p + Eigen::Vector3d(0, 0, alt),
                                                               {30, p.y() + 40, alt},
                                                               {-30, p.y() + 45, alt},
                                                               {30, p.y() + 50, alt}},
                                  false, 2.0));
    }
    TimerHandle camera_timer;
    if (cameras)
      camera_timer = ex.every(from_seconds(0.2), [&] {
        const CameraScene scene = scene_from_world(world);
        for (const MavState& m : world.mavs()) {
          camera.render(scene, nadir_camera_pose(m.position, m.orientation()), world.time_s(),
                        frame);
          ++frames;
        }
      });
    ex.run_for(from_seconds(sim_seconds));
    benchmark::DoNotOptimize(imu);
    benchmark::DoNotOptimize(frames);
    double lowest = 1e9, travelled = 1e9;
    for (std::size_t i = 0; i < s.mavs.size(); ++i) {
      lowest = std::min(lowest, world.mavs()[i].position.z());
      travelled = std::min(travelled, (world.mavs()[i].position - s.mavs[i].position).norm());
    }
    // Evidence that all three fly: the lowest altitude and shortest distance from launch.
    state.counters["min_alt_m"] = lowest;
    state.counters["min_dist_m"] = travelled;
    state.counters["events"] = static_cast<double>(world.events().size());
  }
  state.counters["x_realtime"] = benchmark::Counter(
      sim_seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LockstepCh3ThreeMavs)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
