// Who may say what: the one table of which node may send each signed message type on each
// channel, and how the sender must relate to the content. The Verifier (protocol/signing.hpp)
// consults it for every message before it checks the signature; a message type on a channel the
// table does not list is refused, so a message replayed onto another channel is refused too.
//
//   type              channel                   senders          relation
//   heartbeat_t       AERIE_HEARTBEAT           any role         role field = sender's role
//   agent_status_t    AERIE_STATUS              agent            agent_id = sender
//   odometry_t        AERIE_ODOMETRY            agent            agent_id = sender
//   object_report_t   AERIE_OBJECT              agent            agent_id = sender
//   ack_t             AERIE_ACK                 agent            agent_id = sender
//   dropbox_request_t AERIE_DROPBOX_REQUEST     agent            agent_id = sender
//   dropbox_release_t AERIE_DROPBOX_RELEASE     agent            agent_id = sender
//   dropbox_grant_t   AERIE_DROPBOX_GRANT       ground_station
//   dropbox_deny_t    AERIE_DROPBOX_DENY        ground_station
//   command_t         AERIE_COMMAND             ground_station
//   mission_t         AERIE_MISSION_<id>        ground_station   agent_id = channel's id
//   operator_reply_t  AERIE_OPERATOR_REPLY      ground_station
//   command_t         AERIE_OPERATOR_COMMAND    operator
//   rtcm_t            AERIE_RTCM (and the UDP   ground_station   (the relay runs in the ground
//                     second link)                                station)
//   sim_clock_t       AERIE_SIM_CLOCK           simulator
//
// Replay: a message is accepted only if its (utime, seq) is after the last one accepted from the
// same sender and type, whatever the channel; rtcm_t is the exception, as the relay sends each
// frame on two links with the same header and the receiver's RtcmDedup passes each frame once.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/roster.hpp"

namespace aerie {

// name_of: "ANY", "OWN_AGENT_ID", "OWN_ROLE", "CHANNEL_AGENT_ID".
AERIE_ENUM(Relation, std::uint8_t, kAny, kOwnAgentId, kOwnRole, kChannelAgentId);

struct MessageRule {
  std::string_view type;     // LCM type name, e.g. "odometry_t"
  std::string_view channel;  // exact name, or a prefix followed by an agent id (prefix = true)
  bool prefix = false;
  std::vector<Role> senders;  // roles allowed to send it
  Relation relation = Relation::kAny;
  bool replay_checked = true;
};

// What the policy needs to know of a message's content.
struct MessageFacts {
  std::optional<std::int32_t> agent_id;       // the agent the message is about or from
  std::optional<std::int8_t> heartbeat_role;  // heartbeat_t::role
};

template <class T>
MessageFacts facts_of(const T& msg) {
  MessageFacts f;
  if constexpr (requires { msg.agent_id; }) f.agent_id = msg.agent_id;
  if constexpr (requires { msg.role; }) f.heartbeat_role = msg.role;
  return f;
}

// Every rule, in the order of the table above.
const std::vector<MessageRule>& message_rules();

// The rule for `type` on `channel`; null when the table has none.
const MessageRule* find_rule(std::string_view type, std::string_view channel);

// Empty when `sender` may send a message with `facts` under `rule` on `channel`; otherwise why
// not (for the log).
std::string check_rule(const MessageRule& rule, std::string_view channel, const RosterNode& sender,
                       const MessageFacts& facts);

}  // namespace aerie
