// The Challenge 1 task on board: find the platform on its track, follow it and land on it.
// Camera frames (50 Hz) go through PlatformDetector (with the tracker's prior) into the
// PlatformFilter; each frame then feeds the LandingMachine its events and replans with the
// InterceptionPlanner in the machine's mode; the lidar's samples go through LidarSafety while
// descending; contact turns the motors off. The agent's controller flies horizon(), the plan
// sampled from now.
//
//   SEARCH  plan kSearch (hover over PlatformSearch's point, chosen again every
//           search_period_s) until the tracker converged and saw the deck within
//           converged_seen_s: CONVERGED. A frame without a detection (the detector having
//           searched the whole frame) is negative information for the tracker: the particles in
//           its DetectionFootprint lose weight.
//   FOLLOW  plan kFollow (follow height over the predicted deck); ALIGNED when over the deck,
//           slow relative to it, at the follow height and seeing it, for aligned_for_s; LOST.
//   LAND    plan kFinalApproach; the lidar safety check on every sample below safety_below_m
//           (unsafe_samples failures in a row: UNSAFE); LOST while the camera should see the
//           deck; CONTACT (lidar within contact_range_m, descent stopped): motors off, LANDED.
//   ABORT   plan kFollow; CLIMBED at the follow height: SEARCH (which follows on at once when
//           the tracker still holds the deck).
// `aborts()` counts LAND -> ABORT. The track's pose comes with start() (from the mission).
//
// A node's part on the executor: it subscribes to the HAL's camera and range streams while
// started (the HAL has one handler per stream: nobody else may hold them meanwhile) and never
// sleeps. Deterministic for a seed: frames are handled in their reaction.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "agent/estimation/eskf.hpp"
#include "agent/hal/hal.hpp"
#include "agent/landing/interception_planner.hpp"
#include "agent/landing/landing_machine.hpp"
#include "agent/landing/lidar_safety.hpp"
#include "agent/landing/platform_config.hpp"
#include "agent/landing/platform_detector.hpp"
#include "agent/landing/platform_filter.hpp"
#include "agent/landing/platform_search.hpp"
#include "agent/landing/track.hpp"
#include "agent/navigation/setpoint.hpp"
#include "protocol/executor.hpp"

namespace aerie::landing {

class PlatformLanding {
 public:
  using Pose = std::function<std::optional<estimation::Estimate>()>;

  // @pre hal and executor outlive the task. `pose` gives the estimator's latest estimate.
  // @throws std::invalid_argument for a configuration the planner or safety check refuse (the
  //         detector's and filter's are checked at start() and the first frame).
  PlatformLanding(hal::Hal& hal, Executor& executor, PlatformConfig config, Pose pose);
  ~PlatformLanding();
  PlatformLanding(const PlatformLanding&) = delete;
  PlatformLanding& operator=(const PlatformLanding&) = delete;

  // Begins (or begins again) in SEARCH on the track at `centre_m` [m] [enu] and `heading_deg`
  // [deg] (the mission's), the tracker at its prior; takes the camera and range streams.
  // @throws std::invalid_argument for a track the figure eight refuses.
  void start(const Eigen::Vector2d& centre_m, double heading_deg);
  // Lets go of the streams; the plan is dropped.
  void stop();
  bool active() const { return active_; }

  // The reference from `now` every `step` for `count` samples (the controller's horizon); empty
  // before the first plan. Yaw: the MAV's heading at the plan (the camera is nadir).
  std::vector<navigation::Setpoint> horizon(Time now, Duration step, int count) const;

  LandingState state() const { return machine_.state(); }
  // Touchdown on the deck: the task turned the motors off.
  bool landed() const { return machine_.state() == LandingState::kLanded; }
  int aborts() const { return aborts_; }
  // The tracker (null before start()).
  const PlatformFilter* filter() const { return filter_.get(); }
  const Track* track() const { return track_ ? &*track_ : nullptr; }
  // Frames looked at and frames with a detection, since start().
  int frames() const { return frames_; }
  int detections() const { return detections_; }
  // The search's current hover point (SEARCH), if any.
  const std::optional<SearchPoint>& search_point() const;
  // The last safety check (while descending).
  const std::optional<SafetyResult>& last_safety() const { return last_safety_; }

 private:
  void on_frame(const hal::CameraFrame& f);
  void on_range(const hal::RangeSample& r);
  void events(Time now, const estimation::Estimate& e, const PlatformEstimate& deck);
  void replan(Time now, const estimation::Estimate& e, const PlatformEstimate& deck);
  void fire(LandingEvent ev);

  hal::Hal& hal_;
  Executor& executor_;
  PlatformConfig config_;
  Pose pose_;
  std::optional<PlatformDetector> detector_;  // for the camera of the frames
  InterceptionPlanner planner_;
  LidarSafety safety_;
  LandingMachine machine_;
  Eigen::Vector2d track_centre_ = Eigen::Vector2d::Zero();
  std::optional<Track> track_;
  std::unique_ptr<PlatformFilter> filter_;
  std::optional<PlatformSearch> search_;
  std::optional<NadirFootprint> hover_footprint_;  // at the search altitude, for the search
  std::optional<Time> searched_at_;
  bool active_ = false;
  std::optional<Time> last_frame_, last_seen_, aligned_since_, contact_since_;
  std::vector<std::pair<Time, bool>> window_;  // frames within aligned_for_s: detected?
  int frames_ = 0, detections_ = 0, aborts_ = 0, unsafe_run_ = 0;
  std::optional<SafetyResult> last_safety_;
  std::optional<Plan> plan_;
  Time plan_at_{};
  double plan_yaw_ = 0;
};

}  // namespace aerie::landing
