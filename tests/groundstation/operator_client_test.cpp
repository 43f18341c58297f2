// The operator client against the real mission manager in lockstep: a request answered once and
// no longer re-sent; re-sent every period while nobody answers; key and command-word helpers.
#include "groundstation/operator_client.hpp"

#include <optional>

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(OperatorClient, RequestIsAnsweredOnceAndNotResentAfterwards) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  const Signer signer(operator_key(keys()));
  Verifier verifier(keys());
  OperatorClient client(rig.bus, rig.ex, signer, verifier);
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
  const Signer signer(operator_key(keys()));
  Verifier verifier(keys());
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

TEST(OperatorClient, OperatorKeyAndCommandWords) {
  EXPECT_EQ(operator_key(keys()).id, aerie_msgs::header_t::OPERATOR);
  const std::vector<SigningKey> agent_only = {key(2), key(3)};
  EXPECT_EQ(operator_key(agent_only).id, 2);
  EXPECT_THROW(operator_key({}), std::invalid_argument);
  EXPECT_EQ(operator_command_kind("start"), command_kind_t::START);
  EXPECT_EQ(operator_command_kind("return"), command_kind_t::RETURN_TO_LAUNCH);
  EXPECT_THROW(operator_command_kind("jump"), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::mission_test
