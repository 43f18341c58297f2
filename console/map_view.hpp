// The map: the arena in its enu frame, north up, fitted into a pixel rectangle: boundary and
// holes, keep-outs (red), dropping zone, drop box, each MAV's regions in its colour, its planned
// path (thin, the part flown up to its waypoint index thick), launch point, trail, the MAV as an
// arrow along its velocity (grey when its link is not up), and the objects reported (a dot in the
// object's colour; a ring once picked, a square once delivered). During the arena set-up it shows
// the arena being set up instead, with its plan preview (each MAV's regions filled in its colour,
// its path, no progress) and every corner of the arena and its keep-outs as a handle.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "console/console_model.hpp"
#include "console/setup_client.hpp"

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
  const Eigen::Vector2d& world_centre() const { return world_centre_; }
  const Eigen::Vector2d& pixel_centre() const { return pixel_centre_; }

 private:
  Eigen::Vector2d world_centre_, pixel_centre_;
  double scale_ = 1;
};

// What the map shows instead of the running missions: the arena being set up and its plan
// preview (null: not planned).
struct SetupOverlay {
  const SetupArena& arena;
  const SetupPlan* plan = nullptr;
};

// The extent the map shows: the set-up's arena, else the running arena's boundary, else every
// mission path, trail and MAV position; nullopt when there is nothing to show.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> map_extent(
    const ConsoleModel& model, const FleetSnapshot& fleet, const SetupOverlay* setup = nullptr);

// Where one MAV was drawn, in frame pixels.
struct MavMark {
  int id = 0;
  float x = 0, y = 0;
};

// A corner of the set-up's arena, where it was drawn (frame pixels).
struct CornerHandle {
  Corner corner;
  float x = 0, y = 0;
};

// What one drawing of the map placed where.
struct MapDrawn {
  std::vector<MavMark> mavs;
  std::vector<CornerHandle> handles;      // with a set-up overlay only
  std::optional<MapTransform> transform;  // unset when there was nothing to show
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;   // the map's rectangle
};

// Draws the map into the rest of the current ImGui window, with the set-up overlay when given.
MapDrawn draw_map(const ConsoleModel& model, const FleetSnapshot& fleet,
                  const SetupOverlay* setup = nullptr);

// Triangles covering a simple polygon (either orientation; the first point not repeated), as
// index triples into it: n - 2 of them, none for fewer than three points.
std::vector<std::array<std::size_t, 3>> triangulate(const Ring& ring);

}  // namespace aerie::console
