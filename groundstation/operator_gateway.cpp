#include "groundstation/operator_gateway.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/enum_names.hpp"

namespace aerie {

OperatorGateway::OperatorGateway(Bus& bus, Executor& executor, const Signer& signer,
                                 Verifier& verifier, std::vector<int> fleet,
                                 ReliableCommands& commands, EventLog& log)
    : executor_(executor),
      verifier_(verifier),
      fleet_(std::move(fleet)),
      commands_(commands),
      log_(log),
      reply_pub_(bus, executor, std::string(channels::kOperatorReply),
                 aerie_msgs::header_t::GROUND_STATION, &signer) {
  request_sub_ = subscribe<aerie_msgs::command_t>(
      bus, std::string(channels::kOperatorCommand),
      [this](const aerie_msgs::command_t& c, std::string_view ch) { on_request(c, ch); }, &drops_);
}

void OperatorGateway::log(EventLevel level, std::string text) {
  log_.add(executor_.now(), level, 0, std::move(text));
}

aerie_msgs::operator_reply_t OperatorGateway::reply(const aerie_msgs::command_t& req, bool accepted,
                                                    std::int64_t command_id, std::string reason) {
  aerie_msgs::operator_reply_t r{};
  r.operator_id = req.header.sender;
  r.request_id = req.command_id;
  r.accepted = accepted;
  r.command_id = command_id;
  r.reason = std::move(reason);
  reply_pub_.publish(r);
  return r;
}

void OperatorGateway::on_request(const aerie_msgs::command_t& req, std::string_view channel) {
  const auto refuse = [&](const std::string& why) {
    ++refused_;
    log(EventLevel::kWarning, "refused operator command: " + why);
    reply(req, false, 0, why);
  };
  const Verification v = verifier_.verify(req, channel, executor_.now());
  if (!v.ok()) {
    refuse(v.reason);
    return;
  }
  const auto key = std::make_pair(req.header.sender, req.command_id);
  if (auto it = answered_.find(key); it != answered_.end()) {
    aerie_msgs::operator_reply_t again = it->second;
    reply_pub_.publish(again);  // the operator did not hear the first answer
    return;
  }
  ++requests_;
  std::int64_t id = 0;
  std::string reason;
  const std::string kind = constant_name<aerie_msgs::command_kind_t>(req.kind.value);
  const std::string target = command_target_name(req.target);
  if (req.kind.value < aerie_msgs::command_kind_t::START ||
      req.kind.value > aerie_msgs::command_kind_t::RETURN_TO_LAUNCH) {
    reason = fmt::format("request {}: {} is not a command", req.command_id, kind);
  } else if (req.target != aerie_msgs::command_t::FLEET &&
             std::find(fleet_.begin(), fleet_.end(), req.target) == fleet_.end()) {
    reason = fmt::format("request {}: {} to {}: no such agent in the fleet", req.command_id, kind,
                         target);
  } else {
    id = commands_.command(req.target, req.kind.value);
    reason = id != 0
                 ? fmt::format("command {}: {} to {}", id, kind, target)
                 : fmt::format("request {}: {} to {}: no live agent", req.command_id, kind, target);
  }
  if (id != 0) {
    log(EventLevel::kInfo, fmt::format("operator request {} accepted: {}", req.command_id, reason));
  } else {
    ++refused_;
    log(EventLevel::kWarning, "refused operator command: " + reason);
  }
  answered_.emplace(key, reply(req, id != 0, id, reason));
  answered_order_.push_back(key);
  if (answered_order_.size() > kMemory) {
    answered_.erase(answered_order_.front());
    answered_order_.pop_front();
  }
}

}  // namespace aerie
