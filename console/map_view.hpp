// The map: the arena in its enu frame, north up, fitted into a pixel rectangle: boundary and
// holes, keep-outs (red), dropping zone, drop box, each MAV's regions in its colour, its planned
// path (thin, the part flown up to its waypoint index thick), launch point, trail, the MAV as an
// arrow along its velocity (grey when its link is not up), and the objects reported (a dot in the
// object's colour; a ring once picked, a square once delivered).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "console/console_model.hpp"

namespace aerie::console {

// enu metres <-> frame pixels (y down): a uniform scale that fits `world_min..world_max` into
// the pixel rectangle `pixel_min..pixel_max`, centred, with `margin` pixels around.
class MapTransform {
 public:
  // @pre world_max > world_min in both axes is not required: an empty extent is widened to 1 m.
  MapTransform(Eigen::Vector2d world_min, Eigen::Vector2d world_max, Eigen::Vector2d pixel_min,
               Eigen::Vector2d pixel_max, double margin = 12);
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& enu) const;
  Eigen::Vector2d to_enu(const Eigen::Vector2d& pixel) const;
  double pixels_per_metre() const { return scale_; }

 private:
  Eigen::Vector2d world_centre_, pixel_centre_;
  double scale_ = 1;
};

// The extent the map shows: the arena's boundary, else every mission path, trail and MAV
// position; nullopt when there is nothing to show.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> map_extent(const ConsoleModel& model,
                                                                      const FleetSnapshot& fleet);

// Where one MAV was drawn, in frame pixels.
struct MavMark {
  int id = 0;
  float x = 0, y = 0;
};

// Draws the map into the rest of the current ImGui window; returns where each MAV was drawn.
std::vector<MavMark> draw_map(const ConsoleModel& model, const FleetSnapshot& fleet);

}  // namespace aerie::console
