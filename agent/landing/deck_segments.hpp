// Line segments on the deck plane: image segments reprojected through the camera model and the
// camera's pose (DeckPlane), and the pieces of one straight edge merged. The fisheye bends every
// straight edge, so EDLines cuts it into pieces whose ends still lie on the edge; on the plane the
// pieces are collinear again. Both detectors work on these segments, in metres.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agent/landing/deck_plane.hpp"
#include "agent/landing/detector_config.hpp"
#include "agent/landing/line_segments.hpp"

namespace aerie::landing {

struct DeckSegment {
  Eigen::Vector2d a, b;  // [m] [enu x, y] ends on the deck plane
  double length() const { return (b - a).norm(); }
  Eigen::Vector2d direction() const { return (b - a).normalized(); }
};

// The segments whose both ends reproject onto the plane, longer than `min_length_m`.
std::vector<DeckSegment> to_deck(const std::vector<ImageSegment>& segments, const DeckPlane& plane,
                                 double min_length_m);

// Merges segments that lie on one line (directions within merge_angle_deg, ends within
// merge_offset_m + m_per_px of the longer one's line) and touch or overlap (gap below
// merge_gap_m + 2 m_per_px); the longer segment's line is kept. `m_per_px`: the deck footprint
// of one pixel at the pyramid level the segments came from.
std::vector<DeckSegment> merge_collinear(std::vector<DeckSegment> segments,
                                         const DetectorConfig& config, double m_per_px);

}  // namespace aerie::landing
