// The operator's side of OperatorGateway, for any operator interface (the `aerie command` line, a
// console, a web page): signs a request for a command to one MAV or the FLEET with the
// operator's key, publishes it on channels::kOperatorCommand as sender header_t::OPERATOR,
// re-sends it (freshly signed) every `resend_period` until the ground station answers, and hands
// over the answer: the first signed operator_reply_t on channels::kOperatorReply from
// GROUND_STATION for this operator and request. Replies that fail verification are counted
// (unverified()), never taken.
//
// Requests are stamped with the ground station's clock, not the operator's: the client learns it
// from the ground station's signed heartbeat (its header.utime), so it works against a ground
// station on a simulated clock at any rate. Between heartbeats the stamp moves on with the
// client's own clock for at most kClockExtrapolation (the ground station beats once a second), so
// it is never far ahead of the ground station's clock whatever the rate. Nothing is sent before
// the first heartbeat.
//
// A node on the executor: no waiting of its own; the caller decides how long to wait.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/operator_reply_t.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

// The command_kind_t of an operator word: start, pause, resume, abort, land, return.
// @throws std::invalid_argument naming an unknown word.
std::int8_t operator_command_kind(const std::string& word);

struct OperatorClientOptions {
  Duration resend_period = std::chrono::milliseconds(500);  // until answered
};

class OperatorClient {
 public:
  using AnswerHandler = std::function<void(const aerie_msgs::operator_reply_t&)>;

  static constexpr Duration kClockExtrapolation = std::chrono::milliseconds(500);

  // @pre bus, executor, signer (the operator's: node header_t::OPERATOR) and verifier (the
  //      fleet's roster) outlive the client.
  // @throws std::invalid_argument when the signer is not the operator's.
  OperatorClient(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                 OperatorClientOptions options = {});
  OperatorClient(const OperatorClient&) = delete;
  OperatorClient& operator=(const OperatorClient&) = delete;

  // Sends `kind` (command_kind_t::*) for `target` (an agent id or command_t::FLEET) now and
  // re-sends it until answered; `on_answer` is called once, on the executor, with the answer.
  // Returns the request id (the executor's clock in us, increasing per client).
  std::int64_t request(std::int32_t target, std::int8_t kind, AnswerHandler on_answer);

  // Sends of `request_id` so far (0 for an unknown id; 0 until the ground station was heard).
  int sends(std::int64_t request_id) const;
  // Whether a signed ground-station heartbeat arrived (requests go out from then on).
  bool heard_ground_station() const { return gs_utime_.has_value(); }
  // Replies on the channel that could not be verified (or decoded).
  std::uint64_t unverified() const { return drops_.unauthenticated + drops_.undecodable; }

 private:
  struct Pending {
    aerie_msgs::command_t request{};
    AnswerHandler on_answer;
    int sends = 0;
    TimerHandle resend;
    bool answered = false;
  };
  void on_reply(const aerie_msgs::operator_reply_t& r);
  void send(Pending& p);
  // The ground station's clock as far as the client knows it (its last heartbeat and a little).
  std::optional<Time> ground_clock() const;

  Executor& executor_;
  Verifier& verifier_;
  OperatorClientOptions options_;
  Publisher<aerie_msgs::command_t> pub_;
  std::map<std::int64_t, Pending> pending_;
  std::int64_t last_id_ = 0;
  DropCounter drops_;
  std::optional<std::int64_t> gs_utime_;  // the newest ground-station heartbeat's stamp
  Time gs_heard_at_{};                    // on this executor's clock
  Subscription reply_sub_, heartbeat_sub_;
};

}  // namespace aerie
