// The operator client against the real mission manager in lockstep: a request answered once and
// no longer re-sent; re-sent every period while nobody answers; stamped with the ground
// station's clock learnt from its signed heartbeat, nothing sent before it; command words.
#include "groundstation/operator_client.hpp"

#include <optional>

#include "protocol/heartbeat.hpp"
#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(OperatorClient, RequestIsAnsweredOnceAndNotResentAfterwards) {
  Rig rig;
  const Signer gs(kGs, simulation_key(kGs));
  HeartbeatNode heartbeat(rig.bus, rig.ex, gs, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION);
  rig.manager.start();
  const Signer signer(TestOperator::kOperator, simulation_key(TestOperator::kOperator));
  Verifier verifier(roster());
  OperatorClient client(rig.bus, rig.ex, signer, verifier);
  rig.ex.run_for(1500ms);
  EXPECT_TRUE(client.heard_ground_station());
  std::optional<aerie_msgs::operator_reply_t> answer;
  int answers = 0;
  const std::int64_t id = client.request(aerie_msgs::command_t::FLEET, command_kind_t::PAUSE,
                                         [&](const aerie_msgs::operator_reply_t& r) {
                                           answer = r;
                                           ++answers;
                                         });
  EXPECT_EQ(id, to_utime(rig.ex.now()));
  rig.ex.run_for(100ms);
  ASSERT_TRUE(answer.has_value());
  EXPECT_TRUE(answer->accepted) << answer->reason;
  EXPECT_EQ(answer->request_id, id);
  EXPECT_EQ(client.sends(id), 1);
  rig.ex.run_for(2s);
  EXPECT_EQ(client.sends(id), 1);
  EXPECT_EQ(answers, 1);
  for (int a = 1; a <= 3; ++a)
    EXPECT_EQ(rig.agent(a).kinds, std::vector<std::int8_t>{command_kind_t::PAUSE}) << a;
  // A second request of the same client gets an id of its own.
  const std::int64_t again = client.request(2, command_kind_t::LAND, [](const auto&) {});
  EXPECT_GT(again, id);
  rig.ex.run_for(100ms);
  EXPECT_EQ(rig.agent(2).kinds.back(), command_kind_t::LAND);
  EXPECT_EQ(client.unverified(), 0u);
}

TEST(OperatorClient, RequestIsResentUntilAnswered) {
  LockstepExecutor ex(from_utime(1'760'000'000'000'000));
  InProcessBus bus(ex);
  const Signer gs(kGs, simulation_key(kGs));
  HeartbeatNode heartbeat(bus, ex, gs, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION);
  const Signer signer(TestOperator::kOperator, simulation_key(TestOperator::kOperator));
  Verifier verifier(roster());
  OperatorClient client(bus, ex, signer, verifier);
  int requests = 0;
  auto sub =
      subscribe<aerie_msgs::command_t>(bus, std::string(channels::kOperatorCommand),
                                       [&](const aerie_msgs::command_t&, auto) { ++requests; });
  bool answered = false;
  const std::int64_t id =
      client.request(3, command_kind_t::ABORT, [&](const auto&) { answered = true; });
  ex.run_for(1600ms);  // sent at 0, 0.5, 1.0 and 1.5 s
  EXPECT_EQ(client.sends(id), 4);
  EXPECT_EQ(requests, 4);
  EXPECT_FALSE(answered);
  EXPECT_EQ(client.sends(id + 1000), 0);
}

TEST(OperatorClient, SignsWithTheGroundStationsClock) {
  // The operator's clock is the wall's; the ground station runs on a simulated clock far behind.
  LockstepExecutor ex(from_utime(1'760'000'000'000'000));
  InProcessBus bus(ex);
  LockstepExecutor gs_clock(Time{} + 1000s);
  const Signer gs(kGs, simulation_key(kGs));
  Publisher<aerie_msgs::heartbeat_t> gs_heartbeat(bus, gs_clock, std::string(channels::kHeartbeat),
                                                  kGs, &gs);
  const Signer signer(TestOperator::kOperator, simulation_key(TestOperator::kOperator));
  Verifier verifier(roster());
  OperatorClient client(bus, ex, signer, verifier);
  std::vector<aerie_msgs::command_t> sent;
  auto sub = subscribe<aerie_msgs::command_t>(
      bus, std::string(channels::kOperatorCommand),
      [&](const aerie_msgs::command_t& c, auto) { sent.push_back(c); });
  // An unsigned heartbeat claiming the ground station teaches it nothing.
  Publisher<aerie_msgs::heartbeat_t> fake(bus, ex, std::string(channels::kHeartbeat), kGs);
  aerie_msgs::heartbeat_t hb{};
  hb.role = aerie_msgs::heartbeat_t::ROLE_GROUND_STATION;
  fake.publish(hb);
  client.request(1, command_kind_t::LAND, [](const auto&) {});
  ex.run_for(1200ms);
  EXPECT_TRUE(sent.empty());
  EXPECT_FALSE(client.heard_ground_station());
  gs_heartbeat.publish(hb);
  ex.run_for(10ms);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].header.utime, to_utime(Time{} + 1000s));
  // Between heartbeats the stamp moves on by at most the extrapolation limit.
  ex.run_for(2s);
  ASSERT_GE(sent.size(), 4u);
  EXPECT_EQ(sent.back().header.utime,
            to_utime(Time{} + 1000s + OperatorClient::kClockExtrapolation));
  Verifier gs_side(roster());
  EXPECT_TRUE(gs_side.verify(sent.back(), channels::kOperatorCommand, Time{} + 1001s).ok());
}

TEST(OperatorClient, CommandWords) {
  EXPECT_EQ(operator_command_kind("start"), command_kind_t::START);
  EXPECT_EQ(operator_command_kind("return"), command_kind_t::RETURN_TO_LAUNCH);
  EXPECT_THROW(operator_command_kind("jump"), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::mission_test
