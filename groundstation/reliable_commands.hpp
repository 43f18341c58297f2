// Reliable commands: sends signed command_t (start, pause, resume, abort, land, return to launch;
// to one MAV or the FLEET) on channels::kCommand and re-sends each every `resend_period` until
// every target acknowledged it, giving up (logged) after `max_sends` sends. A target the
// FleetRegistry declares LOST is no longer waited for. Commands on the channel that fail
// verification are someone else's: they are counted and logged as refused.
//
// A node on the executor. It reads acks only through on_ack() (see MissionManager's ack intake).
#pragma once

#include <cstdint>
#include <map>
#include <set>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/command_t.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_registry.hpp"
#include "groundstation/id_clock.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

struct ReliableCommandsOptions {
  Duration resend_period = std::chrono::seconds(1);
  int max_sends = 10;
};

// "FLEET" or "agent N".
std::string command_target_name(std::int32_t target);

class ReliableCommands {
 public:
  struct Pending {
    aerie_msgs::command_t command{};
    std::set<int> waiting;  // targets that have not acked yet
    int sends = 0;
  };

  // Commands go to the MAVs of registry.fleet().
  // @pre every reference outlives the commands.
  ReliableCommands(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                   FleetRegistry& registry, IdClock& ids, EventLog& log,
                   ReliableCommandsOptions options = {});
  ReliableCommands(const ReliableCommands&) = delete;
  ReliableCommands& operator=(const ReliableCommands&) = delete;

  // Sends `kind` (command_kind_t::*) to fleet MAV `target` or command_t::FLEET (every fleet MAV
  // not LOST) and re-sends it until every target acked. Returns the command id; 0 when there is
  // no target (logged).
  std::int64_t command(std::int32_t target, std::int8_t kind);
  // A verified ack of SUBJECT_COMMAND (header.sender == agent_id).
  void on_ack(const aerie_msgs::ack_t& ack);

  const std::map<std::int64_t, Pending>& pending() const { return pending_; }
  // Commands on the channel that failed verification.
  std::uint64_t refused() const { return refused_; }

 private:
  void resend();
  void on_seen(const aerie_msgs::command_t& cmd, std::string_view channel);
  void log(EventLevel level, int agent, std::string text);

  Executor& executor_;
  Verifier& verifier_;
  const FleetRegistry& registry_;
  IdClock& ids_;
  EventLog& log_;
  ReliableCommandsOptions options_;
  Publisher<aerie_msgs::command_t> pub_;
  std::map<std::int64_t, Pending> pending_;
  std::uint64_t refused_ = 0;
  DropCounter drops_;
  Subscription seen_sub_;
  TimerHandle resend_timer_;
};

}  // namespace aerie
