// The simulated camera's frame production, shared by SimHal (lockstep) and RemoteCamera (an agent
// process): (scene, camera pose, lighting time) -> a CameraFrame handed to `deliver` on the
// executor. One code path for both, so a frame is the same pixels whichever of them renders it.
//
//   FrameRenderer r(ex, camera_config(params, seed), params.mount, threading,
//                   [&](const CameraFrame& f) { ... });   // runs on ex
//   r.render(stamp, scene, world_from_camera, t_s);         // from a reaction of ex
//
// Threading:
//   * kCaller: render() renders and delivers in the caller's reaction (deterministic; lockstep).
//   * kOwnThread: render() copies the job to the renderer's own thread and returns at once; the
//     frame is delivered through ex.post() (so `deliver` still runs on the executor's thread, at
//     the then current time, frame.stamp being the time it shows). One frame renders at a time and
//     at most one waits behind it: a newer job replaces the waiting one, which is dropped and
//     counted (a camera that cannot keep up drops frames; the caller never waits for one).
//     Frames are delivered in stamp order.
// The CameraRenderer (texture, ray table) is built at the first frame, on the thread that renders.
#pragma once

#include <Eigen/Geometry>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "agent/hal/hal.hpp"
#include "agent/hal/sim/camera_params.hpp"
#include "agent/hal/sim/camera_renderer.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/executor.hpp"

namespace aerie::hal {

// name_of: "CALLER", "OWN_THREAD".
AERIE_ENUM(RenderThreading, std::uint8_t, kCaller, kOwnThread);

class FrameRenderer {
 public:
  struct Stats {
    std::uint64_t frames = 0;   // delivered
    std::uint64_t dropped = 0;  // kOwnThread: replaced while waiting behind a frame
    double render_s = 0;        // [s] wall time spent rendering the delivered frames, total
    double render_max_s = 0;    // [s] the slowest of them
    double setup_s = 0;         // [s] wall time building the renderer (once, first frame)
  };
  using Deliver = std::function<void(const CameraFrame&)>;

  // `deliver` runs on `ex` for every frame (it may be empty-handed: check inside). With kOwnThread,
  // `ex` must accept post() from another thread (the real-time executor, or a SimClockExecutor on
  // one); a LockstepExecutor does not.
  // @pre ex outlives the renderer.
  FrameRenderer(Executor& ex, CameraConfig config, CameraMount mount, RenderThreading threading,
                Deliver deliver);
  // kOwnThread: waits for the frame in progress, drops the waiting one; frames posted but not yet
  // run on the executor are not delivered.
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // The frame of simulated time `stamp` showing `scene` from `world_from_camera` (OpenCV camera
  // frame -> enu), lit as at `t_s` seconds since the world's start. Call on the executor.
  void render(Time stamp, CameraScene scene, const Eigen::Isometry3d& world_from_camera,
              double t_s);

  // Updated on the executor as frames are delivered.
  const Stats& stats() const { return stats_; }
  RenderThreading threading() const { return threading_; }

 private:
  struct Job {
    Time stamp;
    CameraScene scene;
    Eigen::Isometry3d world_from_camera;
    double t_s = 0;
  };
  struct Rendered {
    CameraFrame frame;
    double render_s = 0;
    std::optional<double> setup_s;  // set on the frame that built the renderer
  };
  Rendered produce(const Job& job);                      // on the rendering thread
  void take(const Rendered& r);                          // on the executor
  void work(const std::weak_ptr<FrameRenderer*>& life);  // the rendering thread

  Executor& ex_;
  CameraConfig config_;
  CameraMount mount_;
  RenderThreading threading_;
  Deliver deliver_;
  std::unique_ptr<CameraRenderer> renderer_;  // used by the rendering thread only
  // Frames are shared and immutable: a frame's pixels are rendered over (render() writes every
  // pixel) only once no receiver holds that frame. A fresh zeroed image per frame, with its page
  // faults, cost a fifth of a lockstep trial. Rendering thread only; a use_count() of 1 means no
  // other thread holds the buffer, so none can copy it any more.
  static constexpr std::size_t kBuffers = 4;
  std::vector<std::shared_ptr<std::vector<std::uint8_t>>> buffers_;
  std::shared_ptr<std::vector<std::uint8_t>> free_buffer(std::size_t bytes);
  Stats stats_;

  // kOwnThread. `life_` is shared with the frames posted back, so one arriving after the renderer
  // is gone is dropped.
  std::shared_ptr<FrameRenderer*> life_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> waiting_;
  bool stop_ = false;
  std::uint64_t dropped_ = 0;  // guarded by mutex_; folded into stats_ on the executor
  std::thread worker_;
};

}  // namespace aerie::hal
