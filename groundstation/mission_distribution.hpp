// Mission distribution: plans the arena among the fleet with coverage/, sends each MAV its signed
// mission_t on channels::mission(id) and re-sends it every `resend_period` until the MAV
// acknowledges (or refuses) it. A MAV the FleetRegistry holds LOST gets no re-sends. Every
// decision goes to the EventLog.
//
// A node on the executor. It reads acks only through on_ack(): the ack intake (MissionManager)
// verifies them once and hands each mission ack here.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/fleet_registry.hpp"
#include "groundstation/id_clock.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

// The arena as sent in missions: boundary, keep-outs, drop box, and the keep-out named "DZ" as
// the dropping zone (empty when there is none).
aerie_msgs::arena_t to_message(const coverage::Arena& arena);

// The mission of one MAV of the fleet.
struct MissionTrack {
  coverage::AgentSpec spec;
  std::optional<coverage::AgentPlan> plan;  // the mission being flown (or sent)
  std::int64_t mission_id = 0;              // 0: none sent
  bool mission_acked = false;
  bool mission_refused = false;
  int mission_sends = 0;  // of the current mission
  aerie_msgs::mission_t mission{};
  std::vector<coverage::Swath> flown_before;  // estimated swaths of missions it no longer flies
};

class MissionDistribution {
 public:
  // One track per MAV of `fleet`; sends nothing until start().
  // @throws coverage::PlanError for a fleet the planner refuses (bad parameters).
  // @pre every reference outlives the distribution.
  MissionDistribution(Bus& bus, Executor& executor, const Signer& signer, FleetRegistry& registry,
                      coverage::Arena arena, FleetConfig fleet, IdClock& ids, EventLog& log,
                      Duration resend_period);
  MissionDistribution(const MissionDistribution&) = delete;
  MissionDistribution& operator=(const MissionDistribution&) = delete;

  // Plans the whole arena among the fleet and sends every mission.
  // @throws coverage::PlanError / ArenaError when the planner refuses the arena (also logged).
  void start();
  // Sends `plan` as a new mission to MAV plan.id (a fleet MAV), replacing its current one.
  void send(const coverage::AgentPlan& plan);
  // An operator's new set-up: `plan` (planned over `arena` with `params`) becomes the initial
  // plan, `arena` and `params` the ones every later mission and re-plan uses, and each MAV gets
  // its mission from it (what it flew before is forgotten: the new plan covers the whole arena).
  // @throws std::invalid_argument, changing nothing, unless `plan` gives every fleet MAV exactly
  //         one mission.
  void replace_plan(coverage::Arena arena, const coverage::PlanParams& params, coverage::Plan plan);
  // A verified ack of SUBJECT_MISSION from a fleet MAV (header.sender == agent_id).
  void on_ack(const aerie_msgs::ack_t& ack);

  // Keeps what MAV `id` flew of its current mission as flown (flown_before), because it will
  // get another mission or none; `drop_plan` forgets its current plan (a lost MAV).
  void retire(int id, bool drop_plan);

  // Estimated swaths flown of MAV `id`'s current mission, up to its reported waypoint_index.
  std::vector<coverage::Swath> flown_of(int id) const;
  // Estimated swaths flown so far by the whole fleet: missions replaced, plus the current ones.
  std::vector<coverage::Swath> flown_swaths() const;
  // Where MAV `id` is by its reported progress: the last waypoint it reached of its current
  // mission, if it reported one.
  std::optional<coverage::Point> reached_waypoint(int id) const;

  const std::map<int, MissionTrack>& missions() const { return tracks_; }
  const std::optional<coverage::Plan>& initial_plan() const { return plan_; }
  const coverage::Arena& arena() const { return arena_; }
  const FleetConfig& fleet() const { return fleet_; }

 private:
  void resend();
  void log(EventLevel level, int agent, std::string text);
  // The MAV's status, when it reports progress on its current mission.
  const aerie_msgs::agent_status_t* progress(const MissionTrack& t) const;

  Executor& executor_;
  const FleetRegistry& registry_;
  coverage::Arena arena_;
  FleetConfig fleet_;
  IdClock& ids_;
  EventLog& log_;
  aerie_msgs::arena_t arena_msg_;
  std::map<int, MissionTrack> tracks_;
  std::map<int, Publisher<aerie_msgs::mission_t>> pubs_;
  std::optional<coverage::Plan> plan_;
  TimerHandle resend_timer_;
};

}  // namespace aerie
