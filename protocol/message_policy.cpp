#include "protocol/message_policy.hpp"

#include <algorithm>
#include <charconv>

#include "protocol/channels.hpp"

namespace aerie {

namespace {

constexpr Role kAgent = Role::kAgent, kGs = Role::kGroundStation, kSim = Role::kSimulator,
               kOp = Role::kOperator;

// The agent id at the end of a per-agent channel name (after the rule's prefix).
std::optional<std::int32_t> channel_id(std::string_view channel, std::string_view prefix) {
  const std::string_view rest = channel.substr(prefix.size());
  std::int32_t id = 0;
  auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), id);
  if (ec != std::errc() || end != rest.data() + rest.size() || rest.empty() || rest[0] == '0')
    return std::nullopt;
  return id;
}

bool matches(const MessageRule& r, std::string_view channel) {
  if (!r.prefix) return channel == r.channel;
  return channel.size() > r.channel.size() && channel.substr(0, r.channel.size()) == r.channel &&
         channel_id(channel, r.channel).has_value();
}

}  // namespace

const std::vector<MessageRule>& message_rules() {
  using namespace channels;
  static const std::vector<MessageRule> rules = {
      {"heartbeat_t", kHeartbeat, false, {kAgent, kGs, kSim, kOp}, Relation::kOwnRole},
      {"agent_status_t", kAgentStatus, false, {kAgent}, Relation::kOwnAgentId},
      {"odometry_t", kOdometry, false, {kAgent}, Relation::kOwnAgentId},
      {"object_report_t", kObjectReport, false, {kAgent}, Relation::kOwnAgentId},
      {"ack_t", kAck, false, {kAgent}, Relation::kOwnAgentId},
      {"dropbox_request_t", kDropboxRequest, false, {kAgent}, Relation::kOwnAgentId},
      {"dropbox_release_t", kDropboxRelease, false, {kAgent}, Relation::kOwnAgentId},
      {"dropbox_grant_t", kDropboxGrant, false, {kGs}, Relation::kAny},
      {"dropbox_deny_t", kDropboxDeny, false, {kGs}, Relation::kAny},
      {"command_t", kCommand, false, {kGs}, Relation::kAny},
      {"mission_t", kMissionPrefix, true, {kGs}, Relation::kChannelAgentId},
      {"operator_reply_t", kOperatorReply, false, {kGs}, Relation::kAny},
      {"command_t", kOperatorCommand, false, {kOp}, Relation::kAny},
      {"rtcm_t", kRtcm, false, {kGs}, Relation::kAny, /*replay_checked=*/false},
      {"sim_clock_t", kSimClock, false, {kSim}, Relation::kAny},
  };
  return rules;
}

const MessageRule* find_rule(std::string_view type, std::string_view channel) {
  const auto& rules = message_rules();
  auto it = std::find_if(rules.begin(), rules.end(), [&](const MessageRule& r) {
    return r.type == type && matches(r, channel);
  });
  return it == rules.end() ? nullptr : &*it;
}

std::string check_rule(const MessageRule& rule, std::string_view channel, const RosterNode& sender,
                       const MessageFacts& facts) {
  if (std::find(rule.senders.begin(), rule.senders.end(), sender.role) == rule.senders.end()) {
    std::string allowed;
    for (Role r : rule.senders) allowed += (allowed.empty() ? "" : ", ") + role_key(r);
    return "role " + role_key(sender.role) + " may not send it (only " + allowed + ")";
  }
  switch (rule.relation) {
    case Relation::kAny:
      return {};
    case Relation::kOwnAgentId:
      if (facts.agent_id == sender.id) return {};
      return "agent " + std::to_string(sender.id) + " speaks for agent " +
             (facts.agent_id ? std::to_string(*facts.agent_id) : std::string("(none)"));
    case Relation::kOwnRole:
      if (facts.heartbeat_role == heartbeat_role(sender.role)) return {};
      return "role " + role_key(sender.role) + " claims heartbeat role " +
             (facts.heartbeat_role ? std::to_string(*facts.heartbeat_role) : std::string("(none)"));
    case Relation::kChannelAgentId: {
      const auto id = channel_id(channel, rule.channel);
      if (id && facts.agent_id == *id) return {};
      return "for agent " +
             (facts.agent_id ? std::to_string(*facts.agent_id) : std::string("(none)")) +
             " on the channel of another";
    }
  }
  return "unknown relation";
}

}  // namespace aerie
