// The Challenge 1 parameters of aerie-agent (`platform.*`, agent/agent_params.cpp): where the
// track lies in the arena (from the mission's scenario: the agent never assumes it), the deck's
// height, the detectors' thresholds, the tracker's noise model, the interception planner's
// modes and limits and the lidar safety check's thresholds. Plain data, no OpenCV.
#pragma once

#include "agent/landing/detector_config.hpp"
#include "agent/landing/interception_planner.hpp"
#include "agent/landing/lidar_safety.hpp"
#include "agent/landing/platform_filter.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {

struct PlatformConfig {
  TrackShape track;
  double deck_height_m = 1.5;  // [m] [enu z] deck plane
  DetectorConfig detector;
  FilterConfig tracker;
  PlannerConfig planner;
  SafetyConfig safety;
};

}  // namespace aerie::landing
