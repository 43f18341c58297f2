// The dashboard's JSON documents, built from the ground station's one fleet model: the fleet
// state (a FleetSnapshot), the plan (the mission manager's arena and each MAV's current mission)
// and events. Field names and units are documented in web/README.md; positions are [m] in the
// arena's enu frame, times [s] on the ground station's executor clock (simulated time in a
// simulation), ages [s].
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "groundstation/event_log.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/logged_fleet.hpp"
#include "groundstation/mission_manager.hpp"

namespace aerie::web {

// {"seq", "t", "level", "agent", "text"}.
nlohmann::json event_json(const Event& event);

// The fleet state: time, snapshot version, per-MAV rows, totals, semaphore, RTK relay health,
// and the newest `max_events` events of the snapshot (newest last).
nlohmann::json fleet_state_json(const FleetSnapshot& snapshot, std::size_t max_events);

// The arena: {"boundary" [[e, n]...], "holes", "keepouts" [{"name", "ring"}], "dropbox",
// "launches" {"id": [e, n]}, "origin" {"latitude_deg", "longitude_deg", "height_m"}}.
nlohmann::json arena_json(const coverage::Arena& arena);

// The planner's answer: "figures" (makespan_s, imbalance, total_length_m, area_m2, ...,
// strategy, decomposition, warnings) and "missions" [{"id", "altitude_m", "swath_m", "regions",
// "path", "launch", "area_m2", "length_m", "time_s"}].
nlohmann::json planned_json(const coverage::Plan& plan);

// The plan: arena boundary, keep-outs, drop box, launch points and per MAV its current mission
// (id, altitude, regions, path). `manager` null (a ground station without missions): null.
nlohmann::json plan_json(const MissionManager* manager);

// The plan of a flight log at a time (LoggedFleet::plan_at), in the same keys: "swath_m" null
// and no "figures" (neither is in the log). nullopt: null.
nlohmann::json plan_json(const std::optional<LoggedPlan>& plan);

// Changes whenever plan_json() would: the missions' ids (0 without a manager).
std::uint64_t plan_signature(const MissionManager* manager);

// {"events": [...seq > since, oldest first], "total", "oldest"}: the snapshot keeps only the
// newest events, so "oldest" (the smallest seq still held, 0 when none) tells a caller whether
// it missed some.
nlohmann::json events_since_json(const FleetSnapshot& snapshot, std::uint64_t since);

}  // namespace aerie::web
