#include "protocol/message_policy.hpp"

#include <gtest/gtest.h>

#include "protocol/channels.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

RosterNode node(std::int32_t id, Role role) { return {id, role, simulation_key(id).public_key()}; }

std::string check(std::string_view type, std::string_view channel, const RosterNode& sender,
                  MessageFacts facts = {}) {
  const MessageRule* rule = find_rule(type, channel);
  if (rule == nullptr) return "no rule";
  return check_rule(*rule, channel, sender, facts);
}

const RosterNode gs = node(1000, Role::kGroundStation), op = node(1002, Role::kOperator),
                 sim = node(1001, Role::kSimulator), agent3 = node(3, Role::kAgent);

TEST(MessagePolicy, CommandsAndMissionsOnlyFromTheGroundStation) {
  EXPECT_EQ(check("command_t", channels::kCommand, gs), "");
  EXPECT_NE(check("command_t", channels::kCommand, agent3), "");
  EXPECT_NE(check("command_t", channels::kCommand, op), "");
  MessageFacts for3{3, std::nullopt};
  EXPECT_EQ(check("mission_t", channels::mission(3), gs, for3), "");
  EXPECT_NE(check("mission_t", channels::mission(4), gs, for3), "");
  EXPECT_NE(check("mission_t", channels::mission(3), agent3, for3), "");
  EXPECT_EQ(find_rule("mission_t", "AERIE_MISSION_"), nullptr);
  EXPECT_EQ(find_rule("mission_t", "AERIE_MISSION_03"), nullptr);
}

TEST(MessagePolicy, OperatorRequestsOnlyFromTheOperator) {
  EXPECT_EQ(check("command_t", channels::kOperatorCommand, op), "");
  EXPECT_NE(check("command_t", channels::kOperatorCommand, gs), "");
  EXPECT_NE(check("command_t", channels::kOperatorCommand, agent3), "");
  EXPECT_EQ(check("operator_reply_t", channels::kOperatorReply, gs), "");
  EXPECT_NE(check("operator_reply_t", channels::kOperatorReply, op), "");
}

TEST(MessagePolicy, AgentsSpeakOnlyForThemselves) {
  for (const char* type : {"odometry_t", "agent_status_t", "object_report_t", "ack_t",
                           "dropbox_request_t", "dropbox_release_t"}) {
    const MessageRule* rule = nullptr;
    for (const MessageRule& r : message_rules())
      if (r.type == type) rule = &r;
    ASSERT_NE(rule, nullptr) << type;
    EXPECT_EQ(check_rule(*rule, rule->channel, agent3, {3, std::nullopt}), "") << type;
    EXPECT_NE(check_rule(*rule, rule->channel, agent3, {2, std::nullopt}), "") << type;
    EXPECT_NE(check_rule(*rule, rule->channel, gs, {3, std::nullopt}), "") << type;
  }
}

TEST(MessagePolicy, LeaseAnswersRtcmAndClock) {
  EXPECT_EQ(check("dropbox_grant_t", channels::kDropboxGrant, gs), "");
  EXPECT_NE(check("dropbox_grant_t", channels::kDropboxGrant, agent3, {3, std::nullopt}), "");
  EXPECT_NE(check("dropbox_deny_t", channels::kDropboxDeny, agent3), "");
  EXPECT_EQ(check("rtcm_t", channels::kRtcm, gs), "");
  EXPECT_NE(check("rtcm_t", channels::kRtcm, agent3), "");
  EXPECT_FALSE(find_rule("rtcm_t", channels::kRtcm)->replay_checked);
  EXPECT_EQ(check("sim_clock_t", channels::kSimClock, sim), "");
  EXPECT_NE(check("sim_clock_t", channels::kSimClock, gs), "");
}

TEST(MessagePolicy, HeartbeatRoleMustBeTheSendersRole) {
  EXPECT_EQ(check("heartbeat_t", channels::kHeartbeat, agent3, {std::nullopt, 0}), "");
  EXPECT_NE(check("heartbeat_t", channels::kHeartbeat, agent3, {std::nullopt, 1}), "");
  EXPECT_EQ(check("heartbeat_t", channels::kHeartbeat, gs, {std::nullopt, 1}), "");
}

TEST(MessagePolicy, TypesOffTheirChannelHaveNoRule) {
  EXPECT_EQ(find_rule("odometry_t", channels::kCommand), nullptr);
  EXPECT_EQ(find_rule("heartbeat_t", "AERIE_HEARTBEAT_X"), nullptr);
  EXPECT_EQ(find_rule("sim_imu_t", channels::kSimClock), nullptr);
}

}  // namespace
}  // namespace aerie
