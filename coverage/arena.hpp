// An arena as an operator sets it up: the flyable area, keep-out zones, the drop box and the
// launch points, read from RFC 7946 GeoJSON (see tests/data/polygons/README.md for the roles) and
// expressed in the shared `enu` frame around the arena's centre.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "coverage/polygon.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/input_error.hpp"

namespace aerie::coverage {

// Thrown for any arena file that cannot be used; the message names the file, the feature
// (index and role/name) and what is wrong.
class ArenaError : public InputError {
 public:
  using InputError::InputError;
};

// The most vertices of an arena, its outer ring, holes and keep-outs together (and so of any one
// ring): the readers refuse a larger ring, the planner a larger arena (coverage/planner.hpp).
inline constexpr std::size_t kMaxArenaVertices = 2'000;

struct Keepout {
  std::string name;
  Ring ring;  // [m] [enu], counter-clockwise
};

struct Arena {
  // Geodetic origin of `enu`: the centre of the arena's longitude/latitude bounding box, at
  // height 0 unless the file says otherwise.
  Geodetic origin;
  PolygonWithHoles boundary;                // [m] [enu]
  std::vector<Keepout> keepouts;            // [m] [enu]
  std::optional<Eigen::Vector2d> dropbox;   // [m] [enu]
  std::map<int, Eigen::Vector2d> launches;  // agent id -> [m] [enu]
};

// The arena with every enu coordinate rounded to a multiple of `grid` [m]. Planning works on the
// snapped arena: WGS84 input comes back to enu with micrometre noise, which would otherwise leave
// slivers between edges meant to coincide (a keep-out drawn along the arena's edge).
Arena snapped(const Arena& arena, double grid = 1e-3);

// Reads an arena from GeoJSON text. Rules: a FeatureCollection; exactly one Polygon feature with
// "role": "arena"; Polygon features with "role": "keepout" (optional "name"); Point features with
// "role": "dropbox" (at most one) or "role": "launch" with an integer "agent" (unique). Rings must
// be closed (first position repeated last) with at least three distinct points; positions are
// [longitude, latitude(, height)] in range. Rings are re-oriented as needed.
// @param source names the input in errors. @throws ArenaError.
Arena parse_arena_geojson(const std::string& text, const std::string& source);

// As parse_arena_geojson, from a file. @throws ArenaError (also for an unreadable file).
Arena load_arena_geojson(const std::filesystem::path& file);

// Reads Aerie's arena YAML (see the README, "Arenas"): either `geojson: FILE` (relative to the
// YAML file) or the parts listed in enu metres around `origin` or in WGS84:
//   origin: {latitude: 24.4672, longitude: 54.6031, height: 0}
//   arena: {enu: [[-45, -30], [45, -30], [45, 30], [-45, 30]], holes: [{enu: [...]}]}
//   keepouts: [{name: DZ, enu: [[-5, -5], [5, -5], [5, 5], [-5, 5]]}]
//   dropbox: {enu: [0, 0]}
//   launches: [{agent: 1, enu: [-41, -3]}]
// ("wgs84: [[lon, lat], ...]" wherever "enu:" is allowed; without an origin, the centre of the
// arena's bounding box). Rings need not repeat their first point.
// @throws aerie::ConfigError (file:line:column, key) or ArenaError.
Arena load_arena_yaml(const std::filesystem::path& file);

// As load_arena_yaml, from text (a request body): the same keys but `geojson`, which would name
// a file and is refused. @param source names the input in errors.
// @throws aerie::ConfigError (source:line:column, key) or ArenaError.
Arena parse_arena_yaml(const std::string& text, const std::string& source);

// load_arena_yaml for .yaml/.yml files, load_arena_geojson otherwise.
Arena load_arena(const std::filesystem::path& file);

}  // namespace aerie::coverage
