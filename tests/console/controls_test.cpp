// Mission control against a real ground station's operator gateway (tests/groundstation's Rig:
// the mission manager on an in-process bus, lockstep, real signing): a command to one MAV is
// answered and shown; a fleet-wide command goes out only when confirmed; a refusal shows the
// gateway's reason; without an operator key nothing is sent.
#include "console/controls.hpp"

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::console {
namespace {

using namespace aerie::mission_test;
constexpr std::int32_t kOperator = aerie_msgs::header_t::OPERATOR;

struct ControlsRig {
  ControlsRig(bool with_key = true)
      : gs_beat(rig.bus, rig.ex, rig.gs_signer, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION),
        controls(rig.bus, rig.ex, roster(),
                 with_key ? std::optional<Signer>(Signer(kOperator, simulation_key(kOperator)))
                          : std::nullopt,
                 log) {
    rig.manager.start();
    rig.ex.run_for(2s);
  }
  Rig rig;
  HeartbeatNode gs_beat;
  EventLog log;
  MissionControls controls;
};

TEST(MissionControls, ACommandToOneMavIsAnsweredAndShown) {
  ControlsRig c;
  ASSERT_TRUE(c.controls.heard_ground_station());
  c.controls.send(2, "pause");
  ASSERT_NE(c.controls.reply(2), nullptr);
  EXPECT_EQ(c.controls.reply(2)->state, CommandReply::State::kWaiting);
  c.rig.ex.run_for(1s);
  const CommandReply* r = c.controls.reply(2);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->word, "pause");
  EXPECT_EQ(r->state, CommandReply::State::kAccepted) << r->reason;
  EXPECT_GT(r->command_id, 0);
  EXPECT_EQ(c.rig.agent(2).kinds, std::vector<std::int8_t>{command_kind_t::PAUSE});
  EXPECT_TRUE(c.rig.agent(1).kinds.empty());
  EXPECT_EQ(c.controls.reply(1), nullptr);
  EXPECT_TRUE(std::any_of(c.log.events().begin(), c.log.events().end(), [](const Event& e) {
    return e.text.starts_with("operator: pause for MAV 2 accepted");
  }));
  EXPECT_THROW(c.controls.send(2, "fly"), std::invalid_argument);
}

TEST(MissionControls, AFleetCommandWaitsForItsConfirmation) {
  ControlsRig c;
  c.controls.arm_fleet("start");
  ASSERT_TRUE(c.controls.armed().has_value());
  c.rig.ex.run_for(2s);
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(c.rig.agent(id).kinds.empty()) << id;
  EXPECT_EQ(c.controls.reply(aerie_msgs::command_t::FLEET), nullptr);
  c.controls.cancel_fleet();
  c.controls.confirm_fleet();  // nothing armed: nothing sent
  c.rig.ex.run_for(1s);
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(c.rig.agent(id).kinds.empty()) << id;
  c.controls.arm_fleet("start");
  c.controls.confirm_fleet();
  EXPECT_FALSE(c.controls.armed().has_value());
  c.rig.ex.run_for(1s);
  const CommandReply* r = c.controls.reply(aerie_msgs::command_t::FLEET);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->state, CommandReply::State::kAccepted) << r->reason;
  for (int id = 1; id <= 3; ++id)
    EXPECT_EQ(c.rig.agent(id).kinds, std::vector<std::int8_t>{command_kind_t::START}) << id;
}

TEST(MissionControls, ARefusalShowsTheGatewaysReason) {
  ControlsRig c;
  c.controls.send(9, "land");  // not a MAV of the fleet
  c.rig.ex.run_for(1s);
  const CommandReply* r = c.controls.reply(9);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->state, CommandReply::State::kRefused);
  EXPECT_FALSE(r->reason.empty());
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(c.rig.agent(id).kinds.empty()) << id;
}

TEST(MissionControls, WithoutAnOperatorKeyNothingIsSent) {
  ControlsRig c(false);
  EXPECT_FALSE(c.controls.can_command());
  c.controls.arm_fleet("abort");
  c.controls.confirm_fleet();
  c.rig.ex.run_for(1s);
  const CommandReply* r = c.controls.reply(aerie_msgs::command_t::FLEET);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->state, CommandReply::State::kRefused);
  EXPECT_NE(r->reason.find("no operator key"), std::string::npos);
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(c.rig.agent(id).kinds.empty()) << id;
}

}  // namespace
}  // namespace aerie::console
