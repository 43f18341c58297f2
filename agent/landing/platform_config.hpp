// The Challenge 1 parameters of aerie-agent (`platform.*`, agent/agent_params.cpp): the track's
// size (its pose in the arena comes with the mission: the agent never assumes it), the deck's
// height, the detectors' thresholds, the tracker's noise model, the detection footprint and the
// active search, the interception planner's
// modes and limits, the lidar safety check's thresholds and the landing task's events. Plain
// data, no OpenCV.
#pragma once

#include <cstdint>

#include "agent/landing/detection_footprint.hpp"
#include "agent/landing/detector_config.hpp"
#include "agent/landing/interception_planner.hpp"
#include "agent/landing/lidar_safety.hpp"
#include "agent/landing/platform_filter.hpp"
#include "agent/landing/platform_search.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {

// When the landing task (platform_landing.hpp) fires the landing machine's events.
struct LandingTaskConfig {
  double max_view_angle_deg = 71.62;  // [deg] the fisheye's image circle (beyond: black)
  // SEARCH -> FOLLOW: the tracker converged and saw the deck this recently. The detector
  // searches a region of interest about the prediction only while the deck was seen this
  // recently (else the whole frame).
  double converged_seen_s = 0.5;  // [s]
  // FOLLOW -> LAND: over the deck within align_radius_m, slower than align_speed_mps relative
  // to it, within align_height_m of the follow height and the deck seen at least
  // align_detection_rate of the frames, all for aligned_for_s.
  double align_radius_m = 0.3;        // [m]
  double align_speed_mps = 0.5;       // [m/s]
  double align_height_m = 0.6;        // [m]
  double align_detection_rate = 0.2;  // [-] over aligned_for_s
  double aligned_for_s = 0.3;         // [s]
  // LOST: no detection for this long (FOLLOW; LAND while higher than blind_height_m over the
  // deck, where the camera still sees it whole), or the tracker no longer converged.
  double lost_after_s = 1.5;    // [s]
  double blind_height_m = 1.0;  // [m] above the deck
  // CONTACT: the lidar within contact_range_m (the legs' height and its noise) while the
  // vertical speed is above -contact_speed_mps (the descent stopped); then motors off.
  double contact_range_m = 0.42;   // [m]
  double contact_speed_mps = 0.2;  // [m/s]
  // The safety check judges every lidar sample below this height over the deck; unsafe_samples
  // failures in a row abort.
  double safety_below_m = 2.5;  // [m]
  int unsafe_samples = 3;
  // SEARCH: a frame without a detection down-weights the particles in the detection footprint
  // by 1 - detection_probability (the detector's per-frame recall there, on the safe side:
  // consecutive frames are alike); the search point is chosen again every search_period_s.
  double detection_probability = 0.5;  // [-]
  double search_period_s = 0.2;        // [s]
  // The take-off's climb speed on a landing mission (the task starts with the take-off; it
  // flies once the take-off height is reached).
  double climb_speed_mps = 2.5;  // [m/s]
  // ABORT -> SEARCH: climbed back to within this of the follow height.
  double climbed_margin_m = 0.3;  // [m]
  std::uint64_t seed = 1;         // the particle filter's
};

struct PlatformConfig {
  TrackShape track;            // size from the parameters; centre and heading from the mission
  double deck_height_m = 1.5;  // [m] [enu z] deck plane
  DetectorConfig detector;
  FilterConfig tracker;
  FootprintConfig footprint;
  SearchConfig search;
  PlannerConfig planner;
  SafetyConfig safety;
  LandingTaskConfig task;
};

}  // namespace aerie::landing
