// Cross detector (paper "Cross Detector"), on the deck-plane segments:
//   1. each segment's line in polar form (angle, offset);
//   2. clusters of two segments on one line (angle and offset close) that point toward each other
//      across a gap: the two arms of one edge of a bar, interrupted where the other bar crosses;
//   3. two clusters whose lines are parallel at about a bar's width: the bar's two edges, four
//      segments in a 2 x 2 parallel configuration;
//   4. the four inner ends bound the square where the bars cross; its centre is the deck centre.
// Rotation-invariant and, on the deck plane, scale-free; it needs the markings (close range) and
// sees the centre when the deck's outline is out of view.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agent/landing/deck_segments.hpp"
#include "agent/landing/detector_config.hpp"

namespace aerie::landing {

struct CrossCandidate {
  Eigen::Vector2d centre;  // [m] [enu x, y] centre of the crossing square
  double heading = 0;      // [rad] direction of the bar, from its longer pair of segments, [0, pi)
  double w1 = 0, w2 = 0;   // [m] bar width at either arm
  double c1 = 0, c2 = 0;   // [m] diagonals of the crossing square (nominal sqrt(2) bar width)
};

// Every bar found in `segments` (see above; the thresholds are DetectorConfig's cross_*).
// `m_per_px`: one pixel's deck footprint, added to the line offset tolerance.
std::vector<CrossCandidate> find_crosses(const std::vector<DeckSegment>& segments,
                                         const DetectorConfig& config, double m_per_px);

}  // namespace aerie::landing
