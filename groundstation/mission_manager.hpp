// Mission distribution: plans the arena among the fleet with coverage/, sends each MAV its signed
// mission_t and re-sends it until the MAV acknowledges it; sends signed operator commands (start,
// pause, resume, abort, land, return to launch; to one MAV or the FLEET) and re-sends them until
// every target acknowledged; notices lost MAVs (no heartbeat_t or agent_status_t for
// `lost_after`) and, when enabled and the MAV was exploring, re-plans its unexplored remainder
// among the live MAVs and sends them updated missions. Every decision goes to the EventLog.
//
// Operator command entry point: a command_t from the operator (header.sender header_t::OPERATOR)
// on channels::kOperatorCommand asks for command(target, kind). The request must be signed (with
// key header_t::OPERATOR when the verifier knows that key, else with any known key), fresh and
// not replayed; its target FLEET or a fleet agent; its kind a command_kind_t constant. Each
// request is answered with a signed operator_reply_t on channels::kOperatorReply carrying the
// request's command_id as request_id and, when accepted, the id of the command sent to the agents
// (which is then re-sent until acked, as command() does). A request refused by verification is
// logged as an event and answered too (refused, with the reason). The same request (sender,
// command_id) sent again, freshly signed, is answered again with the first answer and not
// executed twice, so the operator may re-send until answered.
//
// A node: it reacts to messages and timers on the Executor only. Acks must be signed (ack_t
// carries a signature_t) and come from the agent they name; anything else is refused and logged.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/operator_reply_t.hpp"
#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

struct MissionManagerOptions {
  Duration resend_period = std::chrono::seconds(1);        // missions and commands not yet acked
  Duration lost_after = kLinkLossTimeout;                  // silence that makes a MAV lost
  Duration check_period = std::chrono::milliseconds(100);  // lost-agent check
  int command_max_sends = 10;  // a command is given up (logged) after this many sends
  bool replan = true;          // re-plan a lost MAV's remainder among the others
  // Sends START to the FLEET, once, when every agent has acknowledged its mission and reports a
  // healthy estimator (estimator_health_t::OK: its pre-flight check can pass). Off: the operator
  // starts the mission.
  bool auto_start = false;
};

// The arena as sent in missions: boundary, keep-outs, drop box, and the keep-out named "DZ" as
// the dropping zone (empty when there is none).
aerie_msgs::arena_t to_message(const coverage::Arena& arena);

class MissionManager {
 public:
  enum class Link { kNeverHeard, kUp, kLost };

  struct AgentTrack {
    coverage::AgentSpec spec;
    std::optional<coverage::AgentPlan> plan;  // the mission being flown (or sent)
    std::int64_t mission_id = 0;              // 0: none sent
    bool mission_acked = false;
    bool mission_refused = false;
    int mission_sends = 0;  // of the current mission
    aerie_msgs::mission_t mission{};
    Link link = Link::kNeverHeard;
    std::optional<Time> last_heard;
    std::optional<aerie_msgs::agent_status_t> status;  // newest
    std::optional<Eigen::Vector3d> position;           // [m] [enu] newest odometry
    std::vector<coverage::Swath> flown_before;  // estimated swaths of missions it no longer flies
  };

  struct PendingCommand {
    aerie_msgs::command_t command{};
    std::set<int> waiting;  // targets that have not acked yet
    int sends = 0;
  };

  // Tracks every agent of `fleet`; sends nothing until start().
  // @throws coverage::PlanError for a fleet the planner refuses (bad parameters).
  // @pre bus, executor, signer, verifier and log outlive the manager.
  MissionManager(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                 coverage::Arena arena, FleetConfig fleet, EventLog& log,
                 MissionManagerOptions options = {});
  MissionManager(const MissionManager&) = delete;
  MissionManager& operator=(const MissionManager&) = delete;

  // Plans the whole arena among the fleet and sends every mission (then re-sends until acked).
  // @throws coverage::PlanError / ArenaError when the planner refuses the arena (also logged).
  void start();

  // Sends `kind` (command_kind_t::*) to agent `target` or command_t::FLEET (every agent not lost)
  // and re-sends it until every target acked. Returns the command id; 0 when there is no target
  // (logged).
  std::int64_t command(std::int32_t target, std::int8_t kind);

  void set_replan(bool enabled);
  // When the automatic START went out (auto_start); unset before.
  std::optional<Time> auto_started_at() const { return auto_started_at_; }
  bool replan_enabled() const { return options_.replan; }

  const std::map<int, AgentTrack>& agents() const { return agents_; }
  const std::map<std::int64_t, PendingCommand>& pending_commands() const { return commands_; }
  const std::optional<coverage::Plan>& initial_plan() const { return plan_; }
  const coverage::Arena& arena() const { return arena_; }
  const FleetConfig& fleet() const { return fleet_; }
  int replans() const { return replans_; }
  // Refused acks, commands seen on the bus and operator requests.
  std::uint64_t refused_messages() const { return refused_; }
  // Operator requests answered (accepted or refused; repeats of one request count once).
  std::uint64_t operator_requests() const { return operator_requests_; }

  // Estimated swaths flown so far: missions replaced, plus the current missions up to each
  // agent's reported waypoint_index.
  std::vector<coverage::Swath> flown_swaths() const;

 private:
  void send_mission(AgentTrack& t, const coverage::AgentPlan& plan);
  void resend();
  void check_lost();
  void check_auto_start();
  void heard(int id, Time now);
  void replan_after_loss(int lost_id);
  void on_ack(const aerie_msgs::ack_t& ack, std::string_view channel);
  void on_command_seen(const aerie_msgs::command_t& cmd, std::string_view channel);
  void on_operator_request(const aerie_msgs::command_t& req, std::string_view channel);
  // Publishes the answer to `req` and returns it.
  aerie_msgs::operator_reply_t reply(const aerie_msgs::command_t& req, bool accepted,
                                     std::int64_t command_id, std::string reason);
  std::vector<coverage::Swath> flown_of(const AgentTrack& t) const;  // current mission only
  std::int64_t next_id();
  void log(EventLevel level, int agent, std::string text);

  Bus& bus_;
  Executor& executor_;
  const Signer& signer_;
  Verifier& verifier_;
  coverage::Arena arena_;
  FleetConfig fleet_;
  EventLog& log_;
  MissionManagerOptions options_;
  aerie_msgs::arena_t arena_msg_;

  std::map<int, AgentTrack> agents_;
  std::map<int, Publisher<aerie_msgs::mission_t>> mission_pubs_;
  Publisher<aerie_msgs::command_t> command_pub_;
  Publisher<aerie_msgs::operator_reply_t> reply_pub_;
  // Answers to verified operator requests by (sender, request id), newest kOperatorMemory kept.
  static constexpr std::size_t kOperatorMemory = 1024;
  std::map<std::pair<std::int32_t, std::int64_t>, aerie_msgs::operator_reply_t> answered_;
  std::deque<std::pair<std::int32_t, std::int64_t>> answered_order_;
  std::uint64_t operator_requests_ = 0;
  std::map<std::int64_t, PendingCommand> commands_;
  std::optional<coverage::Plan> plan_;
  std::int64_t last_id_ = 0;
  int replans_ = 0;
  std::optional<Time> auto_started_at_;
  std::uint64_t refused_ = 0;
  DropCounter drops_;

  Subscription heartbeat_sub_, status_sub_, odometry_sub_, ack_sub_, command_sub_, operator_sub_;
  TimerHandle resend_timer_, check_timer_;
};

std::string_view name_of(MissionManager::Link link);

}  // namespace aerie
