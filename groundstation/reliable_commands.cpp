#include "groundstation/reliable_commands.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/enum_names.hpp"

namespace aerie {

namespace {
std::string command_name(std::int8_t kind) {
  return constant_name<aerie_msgs::command_kind_t>(kind);
}
}  // namespace

std::string command_target_name(std::int32_t target) {
  return target == aerie_msgs::command_t::FLEET ? std::string("FLEET")
                                                : "agent " + std::to_string(target);
}

ReliableCommands::ReliableCommands(Bus& bus, Executor& executor, const Signer& signer,
                                   Verifier& verifier, FleetRegistry& registry, IdClock& ids,
                                   EventLog& log, ReliableCommandsOptions options)
    : executor_(executor),
      verifier_(verifier),
      registry_(registry),
      ids_(ids),
      log_(log),
      options_(options),
      pub_(bus, executor, std::string(channels::kCommand), aerie_msgs::header_t::GROUND_STATION,
           &signer) {
  registry.on_link_change([this](int id, LinkState, LinkState to) {
    if (to != LinkState::kLost) return;
    for (auto& [cid, c] : pending_) c.waiting.erase(id);
    std::erase_if(pending_, [](const auto& kv) { return kv.second.waiting.empty(); });
  });
  seen_sub_ = subscribe<aerie_msgs::command_t>(
      bus, std::string(channels::kCommand),
      [this](const aerie_msgs::command_t& c, std::string_view ch) { on_seen(c, ch); }, &drops_);
  resend_timer_ = executor.every(options_.resend_period, [this] { resend(); });
}

void ReliableCommands::log(EventLevel level, int agent, std::string text) {
  log_.add(executor_.now(), level, agent, std::move(text));
}

std::int64_t ReliableCommands::command(std::int32_t target, std::int8_t kind) {
  Pending c;
  const std::vector<int>& fleet = registry_.fleet();
  if (target == aerie_msgs::command_t::FLEET) {
    for (int id : fleet)
      if (registry_.link(id) != LinkState::kLost) c.waiting.insert(id);
  } else if (std::find(fleet.begin(), fleet.end(), target) != fleet.end()) {
    c.waiting.insert(target);
  }
  if (c.waiting.empty()) {
    log(EventLevel::kWarning, target > 0 ? target : 0,
        fmt::format("command {} to {} not sent: no such agent or none live", command_name(kind),
                    command_target_name(target)));
    return 0;
  }
  c.command.target = target;
  c.command.command_id = ids_.next();
  c.command.kind.value = kind;
  c.sends = 1;
  pub_.publish(c.command);
  const std::int64_t id = c.command.command_id;
  log(EventLevel::kInfo, target > 0 ? target : 0,
      fmt::format("command {} sent: {} to {}", id, command_name(kind),
                  command_target_name(target)));
  pending_.emplace(id, std::move(c));
  return id;
}

void ReliableCommands::resend() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    Pending& c = it->second;
    if (c.sends >= options_.max_sends) {
      std::string who;
      for (int a : c.waiting) who += (who.empty() ? "" : ", ") + std::to_string(a);
      log(EventLevel::kError, 0,
          fmt::format("command {} ({} to {}) given up after {} sends; no ack from agent(s) {}",
                      it->first, command_name(c.command.kind.value),
                      command_target_name(c.command.target), c.sends, who));
      it = pending_.erase(it);
      continue;
    }
    ++c.sends;
    pub_.publish(c.command);
    ++it;
  }
}

void ReliableCommands::on_ack(const aerie_msgs::ack_t& ack) {
  auto c = pending_.find(ack.ref_id);
  if (c == pending_.end() || c->second.waiting.erase(ack.agent_id) == 0) return;  // dup
  log(ack.accepted ? EventLevel::kInfo : EventLevel::kWarning, ack.agent_id,
      fmt::format("command {} ({}) {} by agent {}{}", ack.ref_id,
                  command_name(c->second.command.kind.value),
                  ack.accepted ? "acknowledged" : "refused", ack.agent_id,
                  ack.accepted ? "" : ": " + ack.reason));
  if (c->second.waiting.empty()) pending_.erase(c);
}

void ReliableCommands::on_seen(const aerie_msgs::command_t& cmd, std::string_view channel) {
  // Our own commands come back here too; anything on the command channel that fails
  // verification (the ground station alone may command) is someone else's and is reported.
  const Verification v = verifier_.verify(cmd, channel, executor_.now());
  if (!v.ok()) {
    ++refused_;
    log(EventLevel::kWarning, 0, "refused command on the bus: " + v.reason);
  }
}

}  // namespace aerie
