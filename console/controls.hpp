// Mission control: start, pause, resume, abort, land and return for one MAV or for the whole
// fleet, sent through an OperatorClient (signed with the operator's key like `aerie command`, to
// the ground station's operator gateway, re-sent until answered). A fleet-wide command is armed
// first and goes out only when confirmed. Each target keeps the newest request and its answer
// (accepted with the command id, refused with the gateway's reason, or still waiting) to show
// beside the buttons clicked; requests and answers go to the console's event log too.
//
// A node on the executor of the fleet (the OperatorClient's): every call on that thread.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "groundstation/event_log.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/operator_client.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"

namespace aerie::console {

// The operator words, in the order of the buttons: start, pause, resume, abort, land, return.
const std::vector<std::string>& command_words();

struct CommandReply {
  std::string word;             // the command asked
  std::int64_t request_id = 0;  // the OperatorClient's
  enum class State { kWaiting, kAccepted, kRefused } state = State::kWaiting;
  std::string reason;           // the gateway's, once answered
  std::int64_t command_id = 0;  // of the command sent to the agents, when accepted
};

class MissionControls {
 public:
  // `signer`: the operator's (node header_t::OPERATOR); without one the console only watches and
  // every request is refused locally.
  // @pre bus, executor and log outlive the controls.
  // @throws std::invalid_argument when the signer is not the operator's.
  MissionControls(Bus& bus, Executor& executor, const Roster& roster, std::optional<Signer> signer,
                  EventLog& log);
  MissionControls(const MissionControls&) = delete;
  MissionControls& operator=(const MissionControls&) = delete;

  // Whether requests can be sent (an operator key was given).
  bool can_command() const { return client_ != nullptr; }
  // Whether the ground station's heartbeat was heard (requests go out from then on).
  bool heard_ground_station() const;

  // Sends `word` to MAV `target` now. @throws std::invalid_argument for an unknown word.
  void send(int target, const std::string& word);
  // Arms the fleet-wide `word`; nothing is sent before confirm_fleet().
  // @throws std::invalid_argument for an unknown word.
  void arm_fleet(const std::string& word);
  // The fleet-wide command waiting for confirmation, if any.
  const std::optional<std::string>& armed() const { return armed_; }
  // Sends the armed command to the fleet (nothing when none is armed).
  void confirm_fleet();
  void cancel_fleet() { armed_.reset(); }

  // The newest request to `target` (an agent id or command_t::FLEET) and its answer.
  const CommandReply* reply(int target) const;
  // Sends so far of the newest request to `target` (0 when none).
  int sends(int target) const;

 private:
  void request(int target, const std::string& word);

  Executor& executor_;
  EventLog& log_;
  std::optional<Signer> signer_;
  Verifier verifier_;
  std::unique_ptr<OperatorClient> client_;
  std::optional<std::string> armed_;
  std::map<int, CommandReply> replies_;
};

// Draws the fleet-wide buttons (with their confirmation) and one line of buttons per MAV of the
// snapshot, each with its newest reply, into the current ImGui window.
void draw_controls(MissionControls& controls, const FleetSnapshot& snapshot);

}  // namespace aerie::console
