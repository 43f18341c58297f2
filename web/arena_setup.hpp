// The operator's arena set-up through the dashboard: an arena sent as a request body (as the
// ground station's readers take a file), and a planning request turned into the planner's
// parameters and agents for the fleet.
//
// A planning request (POST /api/plan, every key optional; web/README.md):
//   {"mavs": 3,                 // the first N MAVs of the fleet file, 1..fleet size
//    "altitudes": [5, 6, 7],    // [m] one for all or one per MAV; else
//    "altitude_m": 5, "altitude_step_m": 1,   // [m] MAV i at altitude_m + i * step; else the
//                                             //     fleet file's altitudes
//    "fov_deg": 90, "overlap": 0.2, "aspect": 0.75}   // the camera; default the fleet file's
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "groundstation/fleet_config.hpp"

namespace aerie::web {

// The arena in a request body: GeoJSON when the body is a JSON object with "type":
// "FeatureCollection" (coverage::parse_arena_geojson), else Aerie's arena YAML
// (coverage::parse_arena_yaml; JSON written in the YAML's keys is YAML too, which is what the page
// sends after the operator moved a corner). `source` names the body in errors.
// @throws aerie::InputError naming the source, the line:column or feature, and what is wrong:
//         coverage::ArenaError, ConfigError, or coverage::PlanError for an arena the planner does
//         not take (coverage::check_arena: too large, too many vertices).
coverage::Arena parse_arena_body(const std::string& body, const std::string& source);

struct PlanRequest {
  coverage::PlanParams params;
  std::vector<coverage::AgentSpec> agents;  // launch points as agent_specs(fleet, arena)
};

// The planning request `body` (above) for `fleet` over `arena`.
// @throws std::invalid_argument naming the key and what is wrong (not an object, a value of the
//         wrong type, out of range: coverage::check_params's bounds).
PlanRequest parse_plan_request(const nlohmann::json& body, const coverage::Arena& arena,
                               const FleetConfig& fleet);

// What a request without keys asks for: {"mavs", "fleet_ids", "altitudes", "fov_deg",
// "overlap", "aspect"} from the fleet file.
nlohmann::json plan_request_defaults(const FleetConfig& fleet, const coverage::Arena& arena);

}  // namespace aerie::web
