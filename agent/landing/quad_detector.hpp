// Quadrilateral detector (AprilTags' quad search on EDLines segments, paper "Quadrilateral
// Detector"): sequences of four deck-plane segments, each ending where the next begins, closing
// into a convex quadrilateral. Scale-, rotation- and perspective-invariant; it ignores the
// markings, so it sees the deck from far away and in poor light, and finds many false quads that
// the outlier rejection removes (outlier_rejection.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "agent/landing/deck_segments.hpp"
#include "agent/landing/detector_config.hpp"

namespace aerie::landing {

struct Quad {
  std::array<Eigen::Vector2d, 4> corners;  // [m] [enu x, y] in order around the quad
  Eigen::Vector2d centre() const;          // intersection of the diagonals
  double heading() const;                  // [rad] direction of the first side, in [0, pi/2)
};

// Every quad of `segments` (sides at least quad_min_side_m, corners where two sides' lines meet
// within quad_corner_gap_m of both ends, at an angle of at least quad_min_corner_angle_deg),
// each once.
std::vector<Quad> find_quads(const std::vector<DeckSegment>& segments,
                             const DetectorConfig& config);

}  // namespace aerie::landing
