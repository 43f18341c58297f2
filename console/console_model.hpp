// The console's model of the fleet, from the bus alone (the console is not the ground station):
// the ground station's one fleet model (a FleetView over a FleetRegistry of its own, the MAVs of
// the fleet file from the start) and what the ground station and the agents publish beside it:
// each MAV's mission (arena, regions, path) from the ground station's signed mission_t, the RTK
// relay's health (rtcm_relay_health_t, handed to the FleetView as its relay health), the objects
// the agents report (object_report_t), whether the ground station is heard (its signed
// heartbeat), and each MAV's trail.
//
// A node on the executor (the wall clock, or the simulator's clock in a simulated run): every
// reader runs on that executor's thread (the console draws between its reactions). Each
// subscription verifies with a Verifier of its own, so listening beside the registry never makes
// a message look like a replay.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_view.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"

namespace aerie::console {

using Ring = std::vector<Eigen::Vector2d>;  // [m] [enu] first point not repeated

// The arena as the ground station's missions carry it.
struct ArenaView {
  Ring boundary;
  std::vector<Ring> holes;
  std::vector<Ring> keepouts;
  Eigen::Vector2d dropbox{0, 0};  // [m] [enu]
  Ring dropping_zone;
};

// One MAV's mission as the ground station sent it.
struct MissionView {
  std::int64_t mission_id = 0;
  double altitude = 0;        // [m]
  std::vector<Ring> regions;  // outer rings of its part of the arena
  Ring path;                  // waypoints in flying order
  Eigen::Vector2d launch{0, 0};
  Time received{};
};

// The newest report about one object (per reporting agent and track).
struct ObjectView {
  int agent = 0;
  int track = 0;
  std::int8_t event = 0;   // object_report_t::DETECTED ...
  std::int8_t colour = 0;  // object_color_t value
  Eigen::Vector2d position{0, 0};
  Time at{};
};

struct ConsoleModelOptions {
  std::vector<int> fleet;          // the MAV ids shown from the start (the fleet file's)
  std::size_t trail_length = 300;  // positions kept per MAV
  double trail_spacing_m = 0.25;   // a new trail point once the MAV moved this far
  FleetViewOptions view;           // its fleet is set from `fleet`
  Duration ground_station_lost_after = std::chrono::seconds(3);
};

class ConsoleModel {
 public:
  // @pre bus and executor outlive the model.
  ConsoleModel(Bus& bus, Executor& executor, const Roster& roster, ConsoleModelOptions options);
  ConsoleModel(const ConsoleModel&) = delete;
  ConsoleModel& operator=(const ConsoleModel&) = delete;

  // The fleet model's newest snapshot (never null).
  std::shared_ptr<const FleetSnapshot> fleet() const { return view_.snapshot(); }
  // The arena of the newest mission heard, if any.
  const std::optional<ArenaView>& arena() const { return arena_; }
  // The newest mission per MAV id.
  const std::map<int, MissionView>& missions() const { return missions_; }
  // Positions [m] [enu] per MAV id, oldest first.
  const std::map<int, std::deque<Eigen::Vector2d>>& trails() const { return trails_; }
  // The newest report per (agent, track).
  const std::map<std::pair<int, int>, ObjectView>& objects() const { return objects_; }
  // The ground station's heartbeat: its age [s] on this executor's clock, unset if never heard.
  std::optional<double> ground_station_age_s() const;
  // The newest relay health and its age [s] since received.
  std::optional<double> rtk_health_age_s() const;
  // Messages of the console's own subscriptions refused (undecodable, invalid, unauthenticated).
  std::uint64_t refused() const;
  // The console's event log (the fleet model's events, and what the console adds).
  EventLog& log() { return log_; }
  const EventLog& log() const { return log_; }
  Executor& executor() const { return executor_; }

 private:
  void on_mission(const aerie_msgs::mission_t& m);
  void on_object(const aerie_msgs::object_report_t& r);
  void on_rtk(const aerie_msgs::rtcm_relay_health_t& h);
  RtcmRelayHealth rtk_now() const;
  void follow_trails();

  Executor& executor_;
  ConsoleModelOptions options_;
  Verifier registry_verifier_;
  Verifier own_verifier_;
  EventLog log_;
  std::optional<aerie_msgs::rtcm_relay_health_t> rtk_;
  Time rtk_at_{};
  FleetView view_;
  std::optional<ArenaView> arena_;
  std::map<int, MissionView> missions_;
  std::map<int, std::deque<Eigen::Vector2d>> trails_;
  std::map<std::pair<int, int>, ObjectView> objects_;
  std::optional<Time> gs_heard_;
  bool gs_lost_logged_ = false;
  DropCounter drops_;
  Subscription mission_sub_, object_sub_, rtk_sub_, heartbeat_sub_;
  TimerHandle trail_timer_;
};

}  // namespace aerie::console
