// The operator's entry point: a command_t from the operator (header.sender header_t::OPERATOR)
// on channels::kOperatorCommand asks for ReliableCommands::command(target, kind).
//
// The request must be signed (with key header_t::OPERATOR when the verifier knows that key, else
// with any known key), fresh and not replayed; its target FLEET or a fleet MAV; its kind a
// command_kind_t constant from START to RETURN_TO_LAUNCH. Each request is answered with a signed
// operator_reply_t on channels::kOperatorReply carrying the request's command_id as request_id
// and, when accepted, the id of the command sent to the agents (then re-sent until acked). A
// request refused by verification is logged as an event and answered too (refused, with the
// reason). The same request (sender, command_id) sent again, freshly signed, is answered again
// with the first answer and not executed twice, so the operator may re-send until answered; the
// newest kMemory answers are remembered.
//
// A node on the executor.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/operator_reply_t.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/reliable_commands.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

class OperatorGateway {
 public:
  static constexpr std::size_t kMemory = 1024;  // answered requests remembered

  // `fleet`: the MAV ids a request may name. @pre every reference outlives the gateway.
  OperatorGateway(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                  std::vector<int> fleet, ReliableCommands& commands, EventLog& log);
  OperatorGateway(const OperatorGateway&) = delete;
  OperatorGateway& operator=(const OperatorGateway&) = delete;

  // Requests answered (accepted or refused; repeats of one request count once).
  std::uint64_t requests() const { return requests_; }
  // Requests refused (by verification or because of what they ask).
  std::uint64_t refused() const { return refused_; }

 private:
  void on_request(const aerie_msgs::command_t& req, std::string_view channel);
  // Publishes the answer to `req` and returns it.
  aerie_msgs::operator_reply_t reply(const aerie_msgs::command_t& req, bool accepted,
                                     std::int64_t command_id, std::string reason);
  void log(EventLevel level, std::string text);

  Executor& executor_;
  Verifier& verifier_;
  std::vector<int> fleet_;
  ReliableCommands& commands_;
  EventLog& log_;
  Publisher<aerie_msgs::operator_reply_t> reply_pub_;
  // Answers to verified requests by (sender, request id).
  std::map<std::pair<std::int32_t, std::int64_t>, aerie_msgs::operator_reply_t> answered_;
  std::deque<std::pair<std::int32_t, std::int64_t>> answered_order_;
  std::uint64_t requests_ = 0;
  std::uint64_t refused_ = 0;
  DropCounter drops_;
  Subscription request_sub_;
};

}  // namespace aerie
