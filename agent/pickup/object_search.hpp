// The agent's eyes for Challenge 3, a node on the agent's executor: camera frames from the HAL
// -> ObjectObserver (agent/perception: detection, two-point inverse projection with the ground
// normal from the estimator's attitude, camera mounting -> enu) -> ObjectTracker
// (agent/tracking), and the object reports of the fleet on the bus (object_report_t on
// AERIE_OBJECT, signed): its own (DETECTED when a track is confirmed, then at most once a
// report period while it lives; PICKUP_ATTEMPT, PICKED, LOST as the agent says) and the other
// agents' (objects they carry or delivered, which target choice skips).
//
// Frames: while active, every frame is located with the MAV's pose at the frame's stamp (the
// latest estimate, its position moved on by its velocity to the stamp). With a worker thread
// (real time) one frame is processed at a time off the executor and its result posted back;
// a frame arriving while the worker is busy is dropped and counted, never queued, so perception
// can never hold up the control loop. Without it (lockstep) frames are processed in the camera
// reaction, deterministically. While inactive the camera handler is unset (a simulator renders
// nothing).
#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "aerie_msgs/object_report_t.hpp"
#include "agent/estimation/eskf.hpp"
#include "agent/hal/hal.hpp"
#include "agent/perception/object_observer.hpp"
#include "agent/tracking/object_tracker.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie::pickup {

struct SearchConfig {
  tracking::TrackerConfig tracker;
  double measurement_std_m = 0.05;  // [m] per axis, of a located detection
  double ground_height_m = 0;       // [m] enu z of the ground the objects lie on
  bool worker_thread = true;        // detection off the executor, frames dropped while busy
  Duration report_period = std::chrono::seconds(2);   // DETECTED updates of one track
  Duration taken_memory = std::chrono::seconds(300);  // other agents' PICKED/DELIVERED kept
};

struct SearchStats {
  std::uint64_t frames = 0;        // delivered by the camera while active
  std::uint64_t processed = 0;     // located and given to the tracker
  std::uint64_t dropped = 0;       // arrived while the worker was busy
  std::uint64_t failed = 0;        // refused by the observer (camera not above the ground, ...)
  std::uint64_t observations = 0;  // located small discs and large objects
  std::uint64_t reports_sent = 0, reports_received = 0;
  double busy_max_s = 0;  // [s] wall time of the slowest frame
};

class ObjectSearch {
 public:
  using Pose = std::function<std::optional<estimation::Estimate>()>;
  // `pose` gives the latest estimate. @pre hal, bus, executor, signer and verifier outlive the
  // node; `signer` is agent `agent_id`'s.
  ObjectSearch(hal::Hal& hal, Bus& bus, Executor& ex, std::int32_t agent_id, const Signer& signer,
               Verifier& verifier, perception::PerceptionConfig perception, SearchConfig config,
               Pose pose);
  ~ObjectSearch();
  ObjectSearch(const ObjectSearch&) = delete;
  ObjectSearch& operator=(const ObjectSearch&) = delete;

  // Starts (or stops) taking frames, at this detection resolution.
  void set_active(bool active, perception::Resolution resolution = perception::Resolution::kFull);
  bool active() const { return active_; }
  perception::Resolution resolution() const { return resolution_; }

  // The tracker's live tracks (positions at the last frame's time) and one by id.
  const std::vector<tracking::Track>& tracks() const { return tracker_.tracks(); }
  const tracking::Track* track(int id) const;
  // Called after every frame the tracker took.
  std::function<void()> on_tracks;

  // Publishes a report about track `t` (event: an object_report_t constant).
  void report(std::int8_t event, const tracking::Track& t);
  // Horizontal positions of objects other agents reported carried (PICKED) or delivered
  // (DELIVERED, DROPPED_IN_ZONE) within taken_memory.
  std::vector<Eigen::Vector2d> taken() const;

  const SearchStats& stats() const { return stats_; }

 private:
  struct Job {
    hal::CameraFrame frame;
    Eigen::Quaterniond attitude;
    Eigen::Vector3d position;
    perception::Resolution resolution;
  };
  struct Result {
    double stamp_s = 0;  // [s] the frame's
    std::vector<perception::Observation> observations;
    std::string error;  // the observer refused the frame
    double wall_s = 0;  // [s] spent locating
  };
  void on_frame(const hal::CameraFrame& f);
  Result locate(const Job& job);  // on the worker thread with worker_thread
  void take(const Result& r);
  void work();
  void on_report(const aerie_msgs::object_report_t& r);

  hal::Hal& hal_;
  Executor& ex_;
  std::int32_t id_;
  SearchConfig config_;
  Pose pose_;
  perception::ObjectObserver observer_;
  tracking::ObjectTracker tracker_;
  Publisher<aerie_msgs::object_report_t> report_pub_;
  Subscription report_sub_;
  bool active_ = false;
  perception::Resolution resolution_ = perception::Resolution::kFull;
  SearchStats stats_;
  std::map<int, Time> reported_;  // confirmed track id -> its last DETECTED report
  struct Taken {
    Eigen::Vector2d position;
    Time at;
  };
  std::map<std::pair<std::int32_t, std::int32_t>, Taken> taken_;  // (agent, track) -> where

  // The worker (worker_thread only). `life_` is shared with the results posted back, so a
  // result arriving after the node is gone is dropped.
  std::shared_ptr<ObjectSearch*> life_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> job_;  // handed to the worker; set while it is busy
  bool busy_ = false, stop_ = false;
  std::thread worker_;
};

}  // namespace aerie::pickup
