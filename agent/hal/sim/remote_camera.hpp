// The nadir camera of a MAV in a multi-process SIL run: the sim backend's camera driver, rendering
// in the agent's process (images never cross the network). It keeps a mirror of the world's
// renderable state from the ground truth aerie-sim publishes (sim_ground_truth_t on
// AERIE_SIM_TRUTH: every body's kind, colour, pose and carrier, the world's start time and seed)
// plus the static settings from the same scenario file the simulator loaded (the MAV's camera,
// the small disc diameter, the drop box and deck sides: ScenarioCameras), and renders the MAV's
// view with the CameraRenderer SimHal uses, so a frame equals the frame a SimHal would render for
// the same world state (same seed, same lighting, same pixels).
//
// Time: frames are due every 1/rate_hz of simulated time at the simulator's own grid
// (start_utime + k / rate_hz, as SimHal's timer from the world's start) on the agent's
// SimClockExecutor, and are stamped with that time. Each truth message first advances the
// executor to its stamp (truth is simulated time like any sensor stamp). A frame whose time is
// covered by the truth received (newest truth stamp >= frame time) is rendered in its timer
// reaction (the handler runs with now() == stamp); otherwise it waits for the truth that covers
// it and is rendered and delivered then, late (now() > stamp, counted). The MAV's pose and every
// body's are interpolated between the two truth messages around the frame time (linear position,
// slerp attitude); on the truth grid (a 5 Hz camera, 50 Hz truth) they are the published values.
// Frames stop when the truth stops.
//
// Threading: the scene of a frame is taken from the mirror on the executor when the frame is due
// (or its truth arrives); the pixels are drawn by a FrameRenderer (frame_renderer.hpp), the one
// SimHal draws with. RenderThreading::kOwnThread (aerie-agent) draws on the renderer's own thread
// and hands the frame back through the executor, so the agent's control loop never waits for a
// frame: the frame arrives after its stamp by its rendering time, and a frame due while one
// renders and another waits replaces the waiting one (dropped, counted). kCaller draws in the
// reaction (a LockstepExecutor underneath, as in tests): then a frame on time is delivered with
// now() == its stamp.
//
// Back-pressure: after each frame delivered (or skipped: no handler, no MAV in the truth) the
// camera tells the simulator how far it got (RemoteHal::camera_done), and aerie-sim holds the
// world while that lags, as it does for the flight commands. So the world runs no faster than
// this process draws its frames, and frames are dropped only when that report is lost or the
// simulator does not hold (--max-agent-lag 0).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "agent/hal/sim/camera_params.hpp"
#include "agent/hal/sim/camera_renderer.hpp"
#include "agent/hal/sim/frame_renderer.hpp"
#include "agent/hal/sim/remote_hal.hpp"
#include "protocol/bus.hpp"
#include "protocol/sim_clock_executor.hpp"

namespace aerie::hal {

class RemoteCamera final : public CameraSource {
 public:
  struct Stats {
    std::uint64_t truth_messages = 0;  // received
    std::uint64_t truth_stale = 0;     // dropped: stamp not newer than the last one
    std::uint64_t late = 0;            // frames that waited for their truth (past their time)
    std::uint64_t no_mav = 0;          // frames skipped: the MAV was not in the truth
    // The FrameRenderer's: delivered, dropped (kOwnThread), wall time rendering (total, the
    // slowest frame) and building the renderer (once, first frame).
    std::uint64_t frames = 0, dropped = 0;
    double render_s = 0, render_max_s = 0, setup_s = 0;  // [s]
  };

  // Camera of MAV hal.mav_id() as `cameras` (of the scenario file aerie-sim runs:
  // load_scenario_cameras) describes it (camera_for); attaches itself to `hal` (hal.on_camera
  // reaches this camera).
  // `threading`: where the pixels are drawn (see above).
  // @pre hal, bus and ex outlive the camera; the bus dispatches on ex's driver, as for RemoteHal;
  //      with kOwnThread the driver accepts post() from another thread (a RealtimeExecutor).
  // @throws std::invalid_argument when the scenario's camera for the MAV is not enabled.
  RemoteCamera(RemoteHal& hal, Bus& bus, SimClockExecutor& ex, const ScenarioCameras& cameras,
               RenderThreading threading, std::string truth_channel = "AERIE_SIM_TRUTH");
  ~RemoteCamera() override;
  RemoteCamera(const RemoteCamera&) = delete;
  RemoteCamera& operator=(const RemoteCamera&) = delete;

  void on_camera(Hal::Handler<CameraFrame> handler) override;

  Stats stats() const;
  const CameraParams& params() const { return params_; }
  // The world's start and seed as the truth reported them (nullopt before the first message).
  std::optional<Time> world_start() const { return start_; }

  // The scene and the camera pose (world <- camera) at simulated time t from the truth mirror;
  // false when the mirror does not cover t (no truth at or after t) or the MAV is missing.
  bool scene_at(Time t, CameraScene& scene, Eigen::Isometry3d& world_from_camera) const;

 private:
  void on_truth(const aerie_msgs::sim_ground_truth_t& m);
  void frame_due();
  void render(Time t);

  RemoteHal& hal_;
  SimClockExecutor& ex_;
  SceneSizes sizes_;
  CameraParams params_;
  RenderThreading threading_;
  Hal::Handler<CameraFrame> handler_;
  std::unique_ptr<FrameRenderer> renderer_;           // from the first truth (it carries the seed)
  std::deque<aerie_msgs::sim_ground_truth_t> truth_;  // the newest few, oldest first
  std::vector<Time> pending_;                         // frame times awaiting their truth
  std::optional<Time> start_;
  Stats stats_;
  TimerHandle timer_;
  Subscription sub_;
};

}  // namespace aerie::hal
