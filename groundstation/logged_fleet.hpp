// The fleet as a flight log shows it at any moment of the flight: the same FleetSnapshot the
// ground station's FleetView built live (per MAV link, mission, position, battery, RTK,
// estimator, progress, objects, drop-box holder; totals; the relay's health; the score; the
// events), and the plan (arena and each MAV's current mission), rebuilt from the log's rows at a
// chosen time. What `aerie replay` serves.
//
// Seeking is an index look-up: at construction one pass over the flight's rows decodes the
// messages the fleet model reads (heartbeats, status, odometry, missions, acks, drop-box grants
// and releases, relay health, object reports, the simulator's box events) into time-ordered
// arrays per MAV; snapshot_at(t) then binary-searches them (O(MAVs log rows)), and only the
// score is rebuilt by feeding the object reports up to t into a TrialScore (a few hundred at
// most). Nothing reads the database after construction.
//
// Rules, as the live model decides them (groundstation/fleet_registry.hpp, fleet_view.hpp):
//   - a MAV is NEVER_HEARD until its first agent heartbeat or status, UP while the newest is
//     younger than `lost_after`, LOST after; link age counts from the newest heartbeat, status or
//     odometry, odometry age from the newest odometry;
//   - a MAV is shown from the start of the flight when a mission for it is in the log (the live
//     ground station knew it from its fleet file), else from when it is first heard;
//   - status and odometry count only from the agent they name (header sender == agent id),
//   heartbeats
//     only with the agent role, missions only from the ground station; each message's content
//     is checked (protocol/message_checks.hpp) and a row that does not decode is skipped and
//     counted. Signatures are not verified: the log holds no fleet file (a forged message that
//     the live ground station refused may show here);
//   - mission sent = the newest mission_t on AERIE_MISSION_<id> up to t; acked when the agent's
//     accepted ack of that mission id is in the log up to t;
//   - drop-box holder: the agent of the newest grant up to t, until its release or the lease's
//     end (the grant's lease length from its own stamp);
//   - RTK relay: the newest relay-health message up to t (the relay publishes it at 1 Hz);
//   - score: from the drop box's own sensing (the simulator's box events) when the flight has
//     any, else from the agents' object reports, with the default points table;
//   - not in the log, so zero: refused message counts, replan_enabled.
//
// Times: the flight log's one time base (recv_utime, events' utime; groundstation/recorder.hpp),
// as Time; ages [s], positions [m] [enu] of the mission's arena.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/flight_log.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/constants.hpp"
#include "protocol/time.hpp"

namespace aerie {

struct LoggedFleetOptions {
  std::int64_t flight = 0;
  Duration lost_after = kLinkLossTimeout;  // the live registry's default
  std::size_t event_capacity = 200;        // newest events in each snapshot (as FleetView)
};

// One MAV's mission as sent: what the plan document draws.
struct LoggedMission {
  int id = 0;
  std::int64_t mission_id = 0;
  bool acked = false;
  Time sent_at;                         // first sent (resends keep the id)
  double altitude_m = 0;                // [m]
  std::vector<coverage::Ring> regions;  // [m] [enu] outer rings
  coverage::Ring path;                  // [m] [enu] waypoints in flying order
  Eigen::Vector2d launch{0, 0};         // [m] [enu]
};

// The plan at a time: the arena of the newest mission sent (before the first one is sent, the
// first one's: the ground station had it from its start) and each MAV's current mission.
struct LoggedPlan {
  coverage::Arena arena;  // keep-outs named "keepout N" ("DZ" for the dropping zone)
  std::map<int, LoggedMission> missions;  // MAVs with a mission sent up to the time
  // New missions a MAV received after its first (the most of any MAV): the re-plans seen.
  int replans = 0;
  // Changes whenever the missions do (their ids and acks).
  std::uint64_t signature = 0;
};

struct LoggedFleetStats {
  std::uint64_t rows = 0;     // rows of the fleet model's channels read
  std::uint64_t skipped = 0;  // of those, not decodable, failing their check, or wrong sender
  double index_ms = 0;        // [ms] time the construction took
};

class LoggedFleet {
 public:
  // Reads the flight's rows. @throws std::runtime_error for an unknown flight (as flight()) or
  // a database error, naming the file.
  LoggedFleet(const TelemetryDb& db, LoggedFleetOptions options);
  ~LoggedFleet();
  LoggedFleet(const LoggedFleet&) = delete;
  LoggedFleet& operator=(const LoggedFleet&) = delete;

  const FlightInfo& info() const { return info_; }
  // The flight's span: its start and its last row (FlightInfo::last_utime).
  Time start() const { return start_; }
  Time end() const { return end_; }
  bool has_plan() const { return has_plan_; }
  const LoggedFleetStats& stats() const { return stats_; }

  // The fleet at `t` (clamped to [start, end]); snapshot.at = t, version 0 (the caller numbers
  // its snapshots). Events: the newest `event_capacity` up to t, seq counting the flight's events
  // from 1.
  FleetSnapshot snapshot_at(Time t) const;
  // The plan at `t`; nullopt when the flight has no missions (a ground station without arena).
  std::optional<LoggedPlan> plan_at(Time t) const;

  // The newest odometry position of MAV `id` up to `t` [m] [enu]; nullopt when none.
  std::optional<Eigen::Vector3d> position_at(int id, Time t) const;

 private:
  struct Odometry {
    Time at;
    Eigen::Vector3d position, velocity;
  };
  struct Status {
    Time at;
    aerie_msgs::agent_status_t msg;
  };
  struct Mission {
    Time at;
    LoggedMission mission;
    coverage::Arena arena;
  };
  struct Ack {
    Time at;
    std::int64_t mission_id;
  };
  struct Mav {
    bool from_start = false;  // a mission for it is in the log
    std::vector<Time> heard;  // heartbeats and statuses (liveness)
    std::vector<Odometry> odometry;
    std::vector<Status> status;
    std::vector<Mission> missions;  // one per mission id, first sending
    std::vector<Ack> acks;
  };
  struct Grant {
    Time at;
    Time until;  // the lease's end
    int agent;
    std::int64_t fencing_token;
  };
  struct Release {
    Time at;
    int agent;
    std::int64_t fencing_token;
  };
  struct Health {
    Time at;
    aerie_msgs::rtcm_relay_health_t msg;
  };
  struct Report {
    Time at;
    aerie_msgs::object_report_t msg;
  };
  struct BoxEvent {
    Time at;
    aerie_msgs::sim_event_t msg;
  };

  void read_rows(const TelemetryDb& db);
  void read_events(const TelemetryDb& db);
  void add_row(std::string_view channel, Time at, std::span<const std::uint8_t> data);
  std::optional<int> holder_at(Time t) const;
  void add_score(FleetSnapshot& snap, Time t) const;

  LoggedFleetOptions options_;
  FlightInfo info_;
  Time start_, end_;
  LoggedFleetStats stats_;
  std::map<int, Mav> mavs_;
  bool has_plan_ = false;
  std::vector<Grant> grants_;
  std::vector<Release> releases_;
  std::vector<Health> health_;
  std::vector<Report> reports_;
  std::vector<BoxEvent> box_events_;
  std::vector<Event> events_;  // seq 1.. in flight order
};

}  // namespace aerie
