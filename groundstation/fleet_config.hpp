// The fleet file: which MAVs fly, where they launch, how high, with which camera and kinematics.
// YAML read with aerie::Config, so every error names file:line:col and the key, and unknown keys
// are refused.
//
//   camera: {fov_deg: 90, aspect: 0.75, overlap: 0.2}
//   speed_mps: 2.0
//   acceleration_mps2: 4.0
//   altitude_m: 5          # default of the first agent without one, + altitude_step_m per agent
//   altitude_step_m: 1
//   agents:
//     - id: 1
//       altitude_m: 5
//       launch: {east: -40, north: -20}                 # [m] [enu], or
//     - id: 2
//       launch: {latitude: 24.46705, longitude: 54.6027} # [deg] WGS84 (height ignored)
//     - id: 3                                            # no launch: the arena's, else default
//   points: {red: 1, green: 2, blue: 4, yellow: 4, orange: 0}   # per delivered object
//   platform_track: {east: 0, north: 0, heading_deg: 0}  # Challenge 1: land on the platform
//   nodes:                 # the roster: public keys and roles (protocol/roster.hpp)
//     - {id: 1000, role: ground_station, public_key: HEX}
//     - {id: 1, role: agent, public_key: HEX}
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/params.hpp"
#include "protocol/points_table.hpp"
#include "protocol/roster.hpp"

namespace aerie {

struct FleetAgent {
  int id = 0;                                 // 1..999, unique in the file
  std::optional<double> altitude_m;           // [m] above the enu origin, > 0
  std::optional<coverage::Point> launch_enu;  // [m] [enu]
  std::optional<Geodetic> launch_wgs84;       // WGS84; converted with the arena's origin
};

// Challenge 1: where the platform's figure-eight track lies (its size is the agents' parameter).
struct PlatformTrack {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // [m] [enu] where the straights cross
  double heading_deg = 0;  // [deg] line through the circle centres, counter-clockwise from east
};

struct FleetConfig {
  std::string source;  // file name, for logs
  coverage::PlanParams params;
  std::vector<FleetAgent> agents;
  PointsTable points;  // the `points` section over protocol/points_table.hpp's defaults
  Roster roster;       // the nodes section; empty when the file has none
  // Set: the fleet's task is Challenge 1, every mission TASK_LAND_ON_PLATFORM on this track.
  std::optional<PlatformTrack> platform_track;
};

// @throws ConfigError (file:line:col, key) for a syntax error, a missing or unknown key, a value
//         out of range, an empty agent list or a duplicate id, or a bad nodes section
//         (Roster::from_config).
FleetConfig load_fleet(const std::filesystem::path& file);
FleetConfig parse_fleet(const std::string& text, const std::string& source);

// Every key of the fleet file with type, unit, default, range and description (`aerie-gs
// --print-fleet-keys`); "agents[]." stands for each item of the agent list.
std::vector<params::Spec> fleet_keys();

// The planner's agent specs: launch from the fleet file (WGS84 converted into the arena's enu),
// else from the arena's launch point of that id, else the shared default of default_agents();
// altitude from the file, else params.altitude_m + i * params.altitude_step_m.
std::vector<coverage::AgentSpec> agent_specs(const FleetConfig& fleet,
                                             const coverage::Arena& arena);

}  // namespace aerie
