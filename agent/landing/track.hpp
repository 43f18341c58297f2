// The platform's track: a closed path in the arena plane as a piecewise cubic spline (each piece a
// cubic Bezier curve, joined with matching tangent directions), with the lookups the tracker needs
// at camera rate precomputed once so no query iterates (paper "Platform Path Formulation"):
//   * global spline parameter p in [0, 1) <-> arc length s in [0, length) (tables, linear
//     interpolation);
//   * arc length -> position and unit tangent (samples every `sample_step_m`, interpolated);
//   * arena position -> nearest sample (a grid over the track's band, `grid_cell_m` cells, each
//     holding the sample nearest its centre), refined by the sample's tangent to the arc length
//     and signed lateral offset of the nearest centre-line point.
// Arc length runs in the direction the pieces are given; lateral offset is positive to the left
// of that direction. Immutable after construction, so every query is thread-safe.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace aerie::landing {

// Pose and size of the Challenge 1 figure eight in the arena (enu): two circles of radius_m whose
// centres lie centre_distance_m apart on a line through `centre_m` at heading_deg from east,
// joined by two straights that cross at `centre_m`. Driving direction along arc length: the
// straight from the west circle's tangent point to the east one's, clockwise round the east
// circle, back across, counter-clockwise round the west circle (as the simulator drives it).
struct TrackShape {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // [m] [enu] crossing point
  double heading_deg = 0;                              // [deg] centre line from east
  double radius_m = 20;                                // [m]
  double centre_distance_m = 55;                       // [m] > 2 radius_m
  double half_width_m = 1.5;                           // [m] half the road's width
};

struct CubicPiece {
  std::array<Eigen::Vector2d, 4> control;  // Bezier control points [m] [enu]
};

class Track {
 public:
  struct Nearest {
    double s = 0;       // [m] arc length of the nearest centre-line point
    double offset = 0;  // [m] signed lateral distance, + left of the arc-length direction
  };

  // @pre consecutive pieces join (end of one = start of the next, the last joins the first).
  // @throws std::invalid_argument for no pieces, a gap between pieces larger than 1 mm, or a
  //         non-positive step, cell or band.
  explicit Track(std::vector<CubicPiece> pieces, double half_width_m, double sample_step_m = 0.05,
                 double grid_cell_m = 0.25, double grid_band_m = 8);

  // The figure eight of `shape` (straights as straight cubics, each circle in 8 arcs).
  // @throws std::invalid_argument unless radius_m > 0 and centre_distance_m > 2 radius_m.
  static Track figure_eight(const TrackShape& shape);

  double length() const { return length_; }
  double half_width() const { return half_width_; }
  const std::vector<CubicPiece>& pieces() const { return pieces_; }

  // The spline itself at global parameter p in [0, 1) (wrapped), evaluated exactly.
  Eigen::Vector2d spline_point(double p) const;
  // Cached maps between the parameter and arc length (both wrapped into one lap).
  double arc_length_at(double p) const;
  double parameter_at(double s) const;
  // Cached centre-line position [m] and unit tangent at arc length s (wrapped).
  Eigen::Vector2d point(double s) const;
  Eigen::Vector2d tangent(double s) const;
  // The interpolated tangent before normalisation: unit within 1e-6 at the default step.
  Eigen::Vector2d tangent_unnormalised(double s) const;
  // point(s) + offset * left normal(s): the arena position of track coordinates (s, offset).
  Eigen::Vector2d position(double s, double offset) const;
  // The same, and tangent_unnormalised(s) into `tangent` from the same table lookup.
  Eigen::Vector2d position(double s, double offset, Eigen::Vector2d& tangent) const;
  // Nearest centre-line point of q through the grid; nullopt when q is farther than the grid's
  // band from the centre line.
  std::optional<Nearest> nearest(const Eigen::Vector2d& q) const;

  // The cached samples (arc length i * sample_step()), for alternative nearest-point indexes.
  const std::vector<Eigen::Vector2d>& samples() const { return pos_; }
  double sample_step() const { return step_; }

  // Wraps s into [0, length).
  double wrap(double s) const;

 private:
  std::vector<CubicPiece> pieces_;
  double half_width_, step_, length_ = 0;
  std::vector<double> s_of_p_;        // arc length at p = i / (size - 1)
  std::vector<double> p_of_s_;        // parameter at s = i * step
  std::vector<Eigen::Vector2d> pos_;  // centre line at s = i * step
  std::vector<Eigen::Vector2d> tan_;  // unit tangent there
  // Grid: cell (ix, iy) covers origin + cell * [ix, ix + 1) x [iy, iy + 1); -1 outside the band.
  Eigen::Vector2d grid_origin_;
  double cell_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> grid_;
};

}  // namespace aerie::landing
