// The Challenge 1 parameters of aerie-agent (`platform.*`, agent/agent_params.cpp): where the
// track lies in the arena (from the mission's scenario: the agent never assumes it), the deck's
// height, the detectors' thresholds and the tracker's noise model. Plain data, no OpenCV.
#pragma once

#include "agent/landing/detector_config.hpp"
#include "agent/landing/platform_filter.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {

struct PlatformConfig {
  TrackShape track;
  double deck_height_m = 1.5;  // [m] [enu z] deck plane
  DetectorConfig detector;
  FilterConfig tracker;
};

}  // namespace aerie::landing
