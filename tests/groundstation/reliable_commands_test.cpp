// Commands: a FLEET command reaches every agent and is re-sent to the one that did not ack; a
// command to one agent; unsigned or tampered commands on the bus refused and logged.
#include "groundstation/reliable_commands.hpp"
#include "protocol/simulation_keys.hpp"

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(MissionManager, UnsignedOrTamperedCommandIsIgnoredAndLogged) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(2s);
  aerie_msgs::command_t c{};
  c.target = aerie_msgs::command_t::FLEET;
  c.command_id = 42;
  c.kind.value = command_kind_t::ABORT;
  Publisher<aerie_msgs::command_t> forger(rig.bus, rig.ex, std::string(channels::kCommand),
                                          aerie_msgs::header_t::OPERATOR);
  forger.publish(c);  // unsigned
  Signer op(kGs, simulation_key(kGs));
  aerie_msgs::command_t t = c;
  t.header.utime = to_utime(rig.ex.now());
  t.header.sender = kGs;
  t.header.seq = 1000;
  op.sign(t);
  t.kind.value = command_kind_t::LAND;  // tampered after signing
  ASSERT_TRUE(rig.bus.publish(channels::kCommand, encode(t)));
  rig.ex.run_for(2s);
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(rig.agent(id).commands.empty()) << id;
  EXPECT_TRUE(
      rig.logged("refused command on the bus: command_t from 1002 on AERIE_COMMAND: "
                 "unsigned"));
  EXPECT_TRUE(
      rig.logged("refused command on the bus: command_t from 1000 on AERIE_COMMAND: "
                 "signature does not verify"));
  rig.view.rebuild();
  EXPECT_EQ(rig.view.snapshot()->totals.refused_messages, 2u);
}

TEST(MissionManager, CommandToFleetReachesAllAndIsAcked) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  rig.agent(3).silent = true;  // does not ack at first: the command is resent to it
  const std::int64_t id = rig.manager.command(aerie_msgs::command_t::FLEET, command_kind_t::PAUSE);
  ASSERT_NE(id, 0);
  rig.ex.run_for(1200ms);
  ASSERT_EQ(rig.manager.pending_commands().count(id), 1u);
  EXPECT_EQ(rig.manager.pending_commands().at(id).waiting, std::set<int>{3});
  rig.agent(3).silent = false;
  rig.ex.run_for(1s);
  EXPECT_TRUE(rig.manager.pending_commands().empty());
  for (int a = 1; a <= 3; ++a) {
    EXPECT_EQ(rig.agent(a).kinds, std::vector<std::int8_t>{command_kind_t::PAUSE}) << a;
  }
  EXPECT_TRUE(rig.logged("PAUSE to FLEET"));
  EXPECT_TRUE(rig.logged("(PAUSE) acknowledged by agent 3"));
  // One agent only.
  const std::int64_t rtl = rig.manager.command(2, command_kind_t::RETURN_TO_LAUNCH);
  rig.ex.run_for(500ms);
  EXPECT_GT(rtl, id);
  EXPECT_EQ(rig.agent(2).kinds.back(), command_kind_t::RETURN_TO_LAUNCH);
  EXPECT_EQ(rig.agent(1).kinds.size(), 1u);
  EXPECT_TRUE(rig.manager.pending_commands().empty());
}

}  // namespace
}  // namespace aerie::mission_test
