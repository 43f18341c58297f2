// The ground station's mission side, composed of one part per concept, all on one executor:
//   - FleetRegistry: which MAVs are heard or lost, their newest status and odometry;
//   - MissionDistribution: plan the arena, send each MAV its mission until acknowledged;
//   - ReliableCommands: commands to one MAV or the FLEET, re-sent until every target acked;
//   - OperatorGateway: signed operator requests -> commands, each answered;
//   - Replanner: a MAV lost while exploring -> its remainder shared among the others.
// The manager itself is the ack intake (every ack_t verified once, then handed to the missions or
// the commands) and the automatic start.
//
// Acks must be signed (ack_t carries a signature_t) and come from the fleet MAV they name;
// anything else is refused and logged.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "aerie_msgs/ack_t.hpp"
#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/fleet_registry.hpp"
#include "groundstation/id_clock.hpp"
#include "groundstation/mission_distribution.hpp"
#include "groundstation/operator_gateway.hpp"
#include "groundstation/reliable_commands.hpp"
#include "groundstation/replanner.hpp"
#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

struct MissionManagerOptions {
  Duration resend_period = std::chrono::seconds(1);        // missions and commands not yet acked
  Duration lost_after = kLinkLossTimeout;                  // silence that makes a MAV lost
  Duration check_period = std::chrono::milliseconds(100);  // lost-agent and auto-start check
  int command_max_sends = 10;  // a command is given up (logged) after this many sends
  bool replan = true;          // re-plan a lost MAV's remainder among the others
  // Sends START to the FLEET, once, when every agent has acknowledged its mission and reports a
  // healthy estimator (estimator_health_t::OK: its pre-flight check can pass). Off: the operator
  // starts the mission.
  bool auto_start = false;
};

class MissionManager {
 public:
  // Tracks every agent of `fleet` (in its own FleetRegistry); sends nothing until start().
  // @throws coverage::PlanError for a fleet the planner refuses (bad parameters).
  // @pre bus, executor, signer, verifier and log outlive the manager.
  MissionManager(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                 coverage::Arena arena, FleetConfig fleet, EventLog& log,
                 MissionManagerOptions options = {});
  MissionManager(const MissionManager&) = delete;
  MissionManager& operator=(const MissionManager&) = delete;

  // Plans the whole arena among the fleet and sends every mission (then re-sends until acked).
  // @throws coverage::PlanError / ArenaError when the planner refuses the arena (also logged).
  void start() { missions_.start(); }

  // MissionDistribution::replace_plan: the operator's arena and plan, sent to every MAV.
  // @throws std::invalid_argument unless the plan gives every fleet MAV one mission.
  void replace_plan(coverage::Arena arena, const coverage::PlanParams& params,
                    coverage::Plan plan) {
    missions_.replace_plan(std::move(arena), params, std::move(plan));
  }

  // ReliableCommands::command: `kind` to agent `target` or command_t::FLEET; the command id, 0
  // when there is no target (logged).
  std::int64_t command(std::int32_t target, std::int8_t kind) {
    return commands_.command(target, kind);
  }

  void set_replan(bool enabled) { replanner_.set_enabled(enabled); }
  bool replan_enabled() const { return replanner_.enabled(); }
  // When the automatic START went out (auto_start); unset before.
  std::optional<Time> auto_started_at() const { return auto_started_at_; }

  const FleetRegistry& registry() const { return registry_; }
  const std::map<int, MissionTrack>& missions() const { return missions_.missions(); }
  const std::map<std::int64_t, ReliableCommands::Pending>& pending_commands() const {
    return commands_.pending();
  }
  const std::optional<coverage::Plan>& initial_plan() const { return missions_.initial_plan(); }
  const coverage::Arena& arena() const { return missions_.arena(); }
  const FleetConfig& fleet() const { return missions_.fleet(); }
  int replans() const { return replanner_.replans(); }
  // Refused acks, commands seen on the bus and operator requests.
  std::uint64_t refused_messages() const {
    return refused_acks_ + commands_.refused() + gateway_.refused();
  }
  // Operator requests answered (accepted or refused; repeats of one request count once).
  std::uint64_t operator_requests() const { return gateway_.requests(); }
  // MissionDistribution::flown_swaths.
  std::vector<coverage::Swath> flown_swaths() const { return missions_.flown_swaths(); }

 private:
  static std::vector<int> fleet_ids(const FleetConfig& fleet, const coverage::Arena& arena);
  void on_ack(const aerie_msgs::ack_t& ack, std::string_view channel);
  void check_auto_start();
  void log(EventLevel level, std::string text);

  Executor& executor_;
  Verifier& verifier_;
  EventLog& log_;
  MissionManagerOptions options_;
  FleetRegistry registry_;
  IdClock ids_;
  MissionDistribution missions_;
  ReliableCommands commands_;
  OperatorGateway gateway_;
  Replanner replanner_;
  std::optional<Time> auto_started_at_;
  std::uint64_t refused_acks_ = 0;
  DropCounter drops_;
  Subscription ack_sub_;
  TimerHandle auto_start_timer_;
};

}  // namespace aerie
