// The one view model of the fleet that every operator interface reads (web dashboard, ImGui
// console): per MAV link, mission, position, velocity, battery, RTK, estimator, progress, objects
// and drop-box holder; fleet totals; RTK relay link health; the event log.
//
// A node on the executor: it reads what the FleetRegistry knows (the mission manager's when there
// is one, else its own) and rebuilds an immutable Snapshot every `snapshot_period`. snapshot() may
// be called from any thread (a UI thread): it hands out a shared_ptr<const Snapshot> that stays
// valid and never changes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_registry.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"

namespace aerie {

class MissionManager;
class LeaseServer;
class TrialScore;

struct FleetViewOptions {
  Duration snapshot_period = std::chrono::milliseconds(200);
  Duration lost_after = kLinkLossTimeout;  // of its own registry (no MissionManager)
  std::size_t event_capacity = 200;        // events copied into each snapshot
  // The MAV ids its own registry expects (the fleet file's agents); empty: every MAV heard.
  std::vector<int> fleet;
};

struct MavView {
  int id = 0;
  LinkState link = LinkState::kNeverHeard;  // name_of(link): "UP", "LOST", "NEVER_HEARD"
  std::optional<double> link_age_s;         // [s] since anything was heard from it
  std::string mission_state;      // the agent's own name ("EXPLORE"); "" before any status
  std::int64_t mission_id = 0;    // reported by the agent
  std::int64_t mission_sent = 0;  // sent by the ground station (0: none)
  bool mission_acked = false;
  Eigen::Vector3d position{0, 0, 0};  // [m] [enu]
  Eigen::Vector3d velocity{0, 0, 0};  // [m/s] [enu]
  bool has_odometry = false;
  std::optional<double> odometry_age_s;  // [s]
  double battery_voltage = 0;            // [V]
  double battery_remaining = 0;          // [-] 0..1
  std::string rtk_fix;                   // "FIXED", ...
  int rtk_satellites = 0;
  double rtk_correction_age_s = -1;  // [s]; negative = never received
  std::string estimator_health;      // "OK", ...
  int waypoint_index = 0;
  int waypoint_count = 0;
  int objects_carried = 0;
  int objects_delivered = 0;
  bool autonomous_fallback = false;
  bool semaphore_holder = false;
  std::string detail;
  // The trial's score for this MAV (TrialScore): objects and points the shown source credits it
  // with, and what its own reports claim.
  int score_delivered = 0;
  int score_points = 0;
  int reported_delivered = 0;
  int reported_points = 0;
};

// The trial's score (TrialScore): delivered objects and points from the shown source ("box":
// the drop box's own sensing, simulated runs; "reports": the agents' object reports).
struct ScoreView {
  std::string source;
  int delivered = 0;
  int points = 0;
  int in_box = 0;
  int in_zone = 0;
  std::map<std::string, int> by_colour;  // delivered per colour key ("red"), colours with any
  int reported_delivered = 0;
  int reported_points = 0;
};

struct FleetTotals {
  int mavs = 0;
  int up = 0;
  int lost = 0;
  int never_heard = 0;
  int exploring = 0;
  int missions_acked = 0;
  int objects_carried = 0;
  int objects_delivered = 0;
  int waypoints_done = 0;   // sum of waypoint_index
  int waypoints_total = 0;  // sum of waypoint_count
  int replans = 0;
  std::uint64_t refused_messages = 0;  // undecodable + unauthenticated seen by the ground station
};

struct FleetSnapshot {
  Time at;
  std::uint64_t version = 0;  // 1, 2, ... one per rebuild
  std::vector<MavView> mavs;  // by id
  FleetTotals totals;
  std::optional<int> semaphore_holder;
  std::optional<RtcmRelayHealth> rtk;  // when a relay runs
  std::optional<ScoreView> score;      // when the ground station keeps one
  bool replan_enabled = false;
  std::vector<Event> events;  // newest `event_capacity`, oldest first
  std::uint64_t events_total = 0;

  const MavView* mav(int id) const;
  // One line for the periodic status log.
  std::string summary() const;
};

// Building a snapshot's rows, the same for the live view (FleetView) and a recorded flight
// (LoggedFleet).
// The row's fields that the agent's own status carries (mission state and id, battery, RTK,
// estimator, waypoints, objects, fallback, detail).
void set_status(MavView& row, const aerie_msgs::agent_status_t& status);
// The row's score fields: what `score` credits the MAV with and what its reports claim
// (unchanged when the score has not heard of it).
void set_score(MavView& row, const TrialScore& score);
// The fleet's score as the snapshot shows it.
ScoreView score_view(const TrialScore& score);
// Counts a finished row into the totals (MAVs, links, exploring, missions acked, objects,
// waypoints); the fleet-wide fields (replans, refused messages) are the caller's.
void add_to_totals(FleetTotals& totals, const MavView& row);

class FleetView {
 public:
  using RtkHealthFn = std::function<RtcmRelayHealth()>;

  // `manager` (its registry, missions, replan), `lease` (drop-box holder), `score` (the trial's
  // score) and `rtk` are optional.
  // Without a manager the view follows the fleet with a FleetRegistry of its own, over
  // `options.fleet` (empty, no fleet file: every MAV heard is shown).
  // @pre bus, executor, log, verifier, manager and lease outlive the view.
  FleetView(Bus& bus, Executor& executor, EventLog& log, Verifier& verifier,
            const MissionManager* manager = nullptr, const LeaseServer* lease = nullptr,
            const TrialScore* score = nullptr, RtkHealthFn rtk = {}, FleetViewOptions options = {});
  FleetView(const FleetView&) = delete;
  FleetView& operator=(const FleetView&) = delete;

  // The newest snapshot; thread-safe. Never null (an empty one before the first rebuild).
  std::shared_ptr<const FleetSnapshot> snapshot() const;

  // Builds a new snapshot now (on the executor thread); the timer calls this.
  void rebuild();

  // The registry the view reads (the manager's, or its own).
  const FleetRegistry& registry() const { return *registry_; }

  // Status, odometry and heartbeat messages the registry received.
  std::uint64_t messages() const { return registry_->messages(); }

 private:
  Executor& executor_;
  EventLog& log_;
  const MissionManager* manager_;
  const LeaseServer* lease_;
  const TrialScore* score_;
  RtkHealthFn rtk_;
  FleetViewOptions options_;
  std::optional<FleetRegistry> own_registry_;  // when there is no manager
  const FleetRegistry* registry_;
  std::uint64_t version_ = 0;
  std::uint64_t undecodable_logged_ = 0;

  mutable std::mutex mutex_;  // guards snapshot_ (the pointer only)
  std::shared_ptr<const FleetSnapshot> snapshot_;

  TimerHandle timer_;
};

}  // namespace aerie
