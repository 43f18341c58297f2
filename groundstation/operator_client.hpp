// The operator's side of OperatorGateway, for any operator interface (the `aerie command` line, a
// console, a web page): signs a request for a command to one MAV or the FLEET, publishes it on
// channels::kOperatorCommand as sender header_t::OPERATOR, re-sends it (freshly signed) every
// `resend_period` until the ground station answers, and hands over the answer: the first signed
// operator_reply_t on channels::kOperatorReply from GROUND_STATION for this operator and request.
// Replies that fail verification are counted (unverified()), never taken.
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

// The operator's signing key among `keys`: key header_t::OPERATOR if present, else the first.
// @throws std::invalid_argument when `keys` is empty.
const SigningKey& operator_key(const std::vector<SigningKey>& keys);

// The command_kind_t of an operator word: start, pause, resume, abort, land, return.
// @throws std::invalid_argument naming an unknown word.
std::int8_t operator_command_kind(const std::string& word);

struct OperatorClientOptions {
  Duration resend_period = std::chrono::milliseconds(500);  // until answered
};

class OperatorClient {
 public:
  using AnswerHandler = std::function<void(const aerie_msgs::operator_reply_t&)>;

  // @pre bus, executor, signer and verifier outlive the client; the verifier knows the key the
  //      ground station answers with.
  OperatorClient(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                 OperatorClientOptions options = {});
  OperatorClient(const OperatorClient&) = delete;
  OperatorClient& operator=(const OperatorClient&) = delete;

  // Sends `kind` (command_kind_t::*) for `target` (an agent id or command_t::FLEET) now and
  // re-sends it until answered; `on_answer` is called once, on the executor, with the answer.
  // Returns the request id (the executor's clock in us, increasing per client).
  std::int64_t request(std::int32_t target, std::int8_t kind, AnswerHandler on_answer);

  // Sends of `request_id` so far (0 for an unknown id).
  int sends(std::int64_t request_id) const;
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

  Executor& executor_;
  OperatorClientOptions options_;
  Publisher<aerie_msgs::command_t> pub_;
  std::map<std::int64_t, Pending> pending_;
  std::int64_t last_id_ = 0;
  DropCounter drops_;
  Subscription reply_sub_;
};

}  // namespace aerie
