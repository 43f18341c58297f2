// What a run's flight log (the SQLite file the recorder wrote: groundstation/recorder.hpp)
// shows of the run, read back for report.html (cli/run_report_html.hpp) and the demo's
// summary table: each MAV's trajectory, altitude, mission states and RTK over time, the
// simulator's pickups, deliveries, collisions and crashes where they happened, the separation
// of the closest pair over time, drop-box lease requests and denials, and the plan.
//
// Times: seconds since the flight's first row, on the simulated time of the rows (sim_utime)
// when the flight has it, else on the flight log's one time base (recv_utime). Positions: [m]
// [enu] of the mission's arena, from the agents' odometry.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "groundstation/flight_log.hpp"
#include "groundstation/logged_fleet.hpp"
#include "sil/mission_score.hpp"

namespace aerie::cli {

struct TrackPoint {
  double t_s = 0;
  Eigen::Vector3d position{0, 0, 0};  // [m] [enu]
};

// A stretch of time in one state (mission state or RTK fix type): [t0_s, t1_s).
struct StateSpan {
  double t0_s = 0, t1_s = 0;
  std::string name;  // "EXPLORE", "FIXED", ...
};

struct RtkSample {
  double t_s = 0;
  double correction_age_s = -1;  // [s]; negative: no correction received yet
};

struct MavRun {
  int id = 0;
  std::vector<TrackPoint> track;   // odometry, at most one point per kTrackStepS
  std::vector<StateSpan> states;   // from the agent's status (1 Hz); the last until +1 s
  std::vector<StateSpan> rtk_fix;  // from the same status messages
  std::vector<RtkSample> rtk_age;  // one per status message
  std::map<std::string, double> time_in_state_s;  // [s] sum of `states` per name
  int lease_requests = 0;                         // drop-box lease requests it sent
  int lease_denials = 0;  // denials it received (each one is a wait for the box)
};

// One of the simulator's events, placed where its MAV was (the MAV's odometry at that time).
struct PlacedEvent {
  double t_s = 0;
  std::string kind;  // sim_event_kind_t name: "PICKUP", "LANDED_OBJECT", "COLLISION", "CRASH"
  int mav = 0;
  std::string detail;  // LANDED_OBJECT: where the object came to rest: "in_box",
                       // "dropping_zone" or "outside"; the first word of the simulator's detail
  std::optional<Eigen::Vector2d> at;  // [m] [enu]; unset when the MAV had no odometry yet
};

struct SeparationSample {
  double t_s = 0;
  double distance_m = 0;  // [m] 3-D distance of the closest pair of MAVs
};

struct RunReport {
  FlightInfo flight;
  double duration_s = 0;            // [s] from the first row to the last, on the time above
  std::optional<LoggedPlan> plan;   // at the flight's end; unset without missions
  std::vector<MavRun> mavs;         // by id: every MAV with a status or odometry
  std::vector<PlacedEvent> events;  // in time order
  std::vector<SeparationSample> separation;  // every kSeparationStepS while >= 2 MAVs report
};

inline constexpr double kTrackStepS = 0.5;
inline constexpr double kSeparationStepS = 1.0;

// Reads the newest flight of `flight_db`. Rows that do not decode or fail their content check
// (protocol/message_checks.hpp), and status or odometry not sent by the MAV they name, are
// skipped. @throws std::runtime_error naming the file: missing, not a flight log, no flight.
RunReport read_run_report(const std::filesystem::path& flight_db);

// The end-of-run table for the terminal: per MAV distance, detections, picks, deliveries and
// time in each state (the score's figures beside the report's times); fleet: discs delivered,
// points, minimum separation, lease denials. MAVs are matched by id; a MAV missing from one side
// shows "-" there.
std::string summary_table(const RunReport& report, const sil::MissionScore& score);

}  // namespace aerie::cli
