// Operator requests: a signed one is executed, acked by the agents, answered with the command id,
// and a re-send is not executed twice; unsigned, replayed, tampered, agent-key, agent-sender,
// unknown-MAV and unknown-kind requests are refused, logged and answered.
#include "groundstation/operator_gateway.hpp"

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(OperatorCommand, SignedRequestIsExecutedAckedByAgentsAndAnswered) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  TestOperator op(rig.bus, rig.ex);
  rig.agent(3).silent = true;  // acks late: the ground station re-sends to it
  op.request(7001, aerie_msgs::command_t::FLEET, command_kind_t::PAUSE);
  rig.ex.run_for(100ms);
  const auto* r = op.reply_to(7001);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->accepted) << r->reason;
  EXPECT_EQ(r->operator_id, TestOperator::kOperator);
  EXPECT_EQ(r->header.sender, kGs);
  ASSERT_EQ(rig.manager.pending_commands().count(r->command_id), 1u);
  EXPECT_EQ(rig.manager.pending_commands().at(r->command_id).waiting, std::set<int>{3});
  EXPECT_NE(r->reason.find("PAUSE to FLEET"), std::string::npos) << r->reason;
  const std::int64_t command_id = r->command_id;
  rig.agent(3).silent = false;
  rig.ex.run_for(1s);
  EXPECT_TRUE(rig.manager.pending_commands().empty());
  for (int a = 1; a <= 3; ++a) {
    EXPECT_EQ(rig.agent(a).kinds, std::vector<std::int8_t>{command_kind_t::PAUSE}) << a;
    EXPECT_EQ(rig.agent(a).commands, std::set<std::int64_t>{command_id}) << a;
  }
  EXPECT_TRUE(rig.logged("operator request 7001 accepted: command"));

  // The same request re-sent (freshly signed, as `aerie command` re-sends until answered): the
  // first answer again, nothing executed twice.
  op.request(7001, aerie_msgs::command_t::FLEET, command_kind_t::PAUSE);
  rig.ex.run_for(1s);
  ASSERT_EQ(op.replies.size(), 2u);
  EXPECT_EQ(op.replies[1].command_id, command_id);
  EXPECT_TRUE(op.replies[1].accepted);
  for (int a = 1; a <= 3; ++a) EXPECT_EQ(rig.agent(a).kinds.size(), 1u) << a;
  EXPECT_EQ(rig.manager.operator_requests(), 1u);

  // One MAV only, every kind.
  const std::int8_t kinds[] = {command_kind_t::START,  command_kind_t::PAUSE,
                               command_kind_t::RESUME, command_kind_t::ABORT,
                               command_kind_t::LAND,   command_kind_t::RETURN_TO_LAUNCH};
  std::int64_t rid = 8000;
  for (std::int8_t k : kinds) {
    op.request(++rid, 2, k);
    rig.ex.run_for(500ms);
    ASSERT_NE(op.reply_to(rid), nullptr);
    EXPECT_TRUE(op.reply_to(rid)->accepted);
    EXPECT_EQ(rig.agent(2).kinds.back(), k);
  }
  EXPECT_EQ(rig.agent(1).kinds.size(), 1u);
  EXPECT_EQ(rig.agent(2).kinds.size(), 7u);
  EXPECT_EQ(rig.manager.refused_messages(), 0u);
}

TEST(OperatorCommand, UnsignedReplayedForgedAndBadRequestsAreRefusedLoggedAndAnswered) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  TestOperator op(rig.bus, rig.ex);

  // Unsigned.
  aerie_msgs::command_t c{};
  c.command_id = 1;
  c.target = aerie_msgs::command_t::FLEET;
  c.kind.value = command_kind_t::ABORT;
  Publisher<aerie_msgs::command_t> unsigned_pub(
      rig.bus, rig.ex, std::string(channels::kOperatorCommand), TestOperator::kOperator);
  unsigned_pub.publish(c);
  rig.ex.run_for(100ms);
  ASSERT_NE(op.reply_to(1), nullptr);
  EXPECT_FALSE(op.reply_to(1)->accepted);
  EXPECT_NE(op.reply_to(1)->reason.find("unsigned"), std::string::npos);
  EXPECT_TRUE(
      rig.logged("refused operator command: command_t from 1002 on "
                 "AERIE_OPERATOR_COMMAND: unsigned"));

  // Replayed: a valid request's bytes sent again are refused (the first one was executed).
  const aerie_msgs::command_t sent = op.request(2, 1, command_kind_t::LAND);
  rig.ex.run_for(100ms);
  ASSERT_NE(op.reply_to(2), nullptr);
  EXPECT_TRUE(op.reply_to(2)->accepted);
  ASSERT_TRUE(rig.bus.publish(channels::kOperatorCommand, encode(sent)));
  rig.ex.run_for(100ms);
  ASSERT_EQ(op.replies.size(), 3u);
  EXPECT_FALSE(op.replies.back().accepted);
  EXPECT_NE(op.replies.back().reason.find("replay"), std::string::npos) << op.replies.back().reason;
  EXPECT_EQ(rig.agent(1).kinds, std::vector<std::int8_t>{command_kind_t::LAND});

  // Tampered after signing.
  aerie_msgs::command_t t = sent;
  t.header.seq += 10;
  t.header.utime = to_utime(rig.ex.now());
  op.signer.sign(t);
  t.kind.value = command_kind_t::START;
  ASSERT_TRUE(rig.bus.publish(channels::kOperatorCommand, encode(t)));
  rig.ex.run_for(100ms);
  EXPECT_TRUE(rig.logged("signature does not verify"));

  // An agent's key cannot speak for the operator; an agent cannot send operator requests.
  TestOperator agent_key(rig.bus, rig.ex, /*key_id=*/1);
  agent_key.request(3, aerie_msgs::command_t::FLEET, command_kind_t::ABORT);
  TestOperator agent_sender(rig.bus, rig.ex, /*key_id=*/1, /*sender=*/1);
  agent_sender.request(4, aerie_msgs::command_t::FLEET, command_kind_t::ABORT);
  // No such agent; not a command kind.
  op.request(5, 9, command_kind_t::LAND);
  op.request(6, 2, 42);
  rig.ex.run_for(2s);
  EXPECT_TRUE(rig.logged(
      "command_t from 1002 on AERIE_OPERATOR_COMMAND: signature does not verify with the "
      "sender's key"));
  EXPECT_TRUE(rig.logged(
      "command_t from 1 on AERIE_OPERATOR_COMMAND: role agent may not send it (only operator)"));
  EXPECT_TRUE(rig.logged("request 5: LAND to agent 9: no such agent in the fleet"));
  // Not a command kind: the content check drops it at reception, unanswered.
  EXPECT_EQ(op.reply_to(6), nullptr);
  ASSERT_NE(op.reply_to(5), nullptr);
  EXPECT_FALSE(op.reply_to(5)->accepted);
  EXPECT_EQ(op.reply_to(5)->command_id, 0);
  for (int a = 2; a <= 3; ++a) EXPECT_TRUE(rig.agent(a).kinds.empty()) << a;
  EXPECT_EQ(rig.agent(1).kinds.size(), 1u);
  EXPECT_EQ(rig.manager.refused_messages(), 6u);
  // Agents never act on the operator channel: only the ground station's commands reach them.
  rig.view.rebuild();
  EXPECT_EQ(rig.view.snapshot()->totals.refused_messages, 6u);
}

}  // namespace
}  // namespace aerie::mission_test
