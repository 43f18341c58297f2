// The mission manager as a whole: the automatic start once every agent acked and is healthy, and
// the ack intake (unsigned, tampered and impostor acks refused and logged).
#include "groundstation/mission_manager.hpp"

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(MissionManager, AutoStartWaitsForEveryAckAndHealthyEstimatorThenStartsOnce) {
  Rig rig(/*replan=*/true, /*auto_start=*/true);
  rig.agent(3).estimator = aerie_msgs::estimator_health_t::INITIALIZING;
  rig.manager.start();
  rig.ex.run_for(5s);
  EXPECT_FALSE(rig.manager.auto_started_at().has_value());
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(rig.agent(id).kinds.empty());
  rig.agent(3).estimator = aerie_msgs::estimator_health_t::OK;
  rig.ex.run_for(2s);  // the next status report says OK
  ASSERT_TRUE(rig.manager.auto_started_at().has_value());
  rig.ex.run_for(10s);
  for (int id = 1; id <= 3; ++id)
    EXPECT_EQ(rig.agent(id).kinds, std::vector<std::int8_t>{command_kind_t::START}) << id;
  EXPECT_TRUE(rig.logged("is healthy: START"));
}

TEST(MissionManager, WithoutAutoStartNothingIsStarted) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(10s);
  EXPECT_FALSE(rig.manager.auto_started_at().has_value());
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(rig.agent(id).kinds.empty());
}

TEST(MissionManager, UnsignedOrTamperedAckIsIgnoredAndLogged) {
  Rig rig;
  for (int id = 1; id <= 3; ++id) rig.agent(id).ack_missions = false;
  rig.manager.start();
  rig.ex.run_for(500ms);
  const std::int64_t mission = rig.agent(1).mission.mission_id;
  ASSERT_NE(mission, 0);

  aerie_msgs::ack_t a{};
  a.agent_id = 1;
  a.subject = aerie_msgs::ack_t::SUBJECT_MISSION;
  a.ref_id = mission;
  a.accepted = true;
  Publisher<aerie_msgs::ack_t> unsigned_pub(rig.bus, rig.ex, std::string(channels::kAck), 1);
  unsigned_pub.publish(a);
  // Tampered: signed by agent 1, then the reference changed.
  Signer s1(1, simulation_key(1));
  aerie_msgs::ack_t t = a;
  t.header.utime = to_utime(rig.ex.now());
  t.header.sender = 1;
  t.header.seq = 100;
  t.ref_id = mission - 1;
  s1.sign(t);
  t.ref_id = mission;
  ASSERT_TRUE(rig.bus.publish(channels::kAck, encode(t)));
  // Agent 2 acknowledging for agent 1.
  Signer s2(2, simulation_key(2));
  Publisher<aerie_msgs::ack_t> impostor(rig.bus, rig.ex, std::string(channels::kAck), 2, &s2);
  impostor.publish(a);
  rig.ex.run_for(3s);
  EXPECT_FALSE(rig.manager.missions().at(1).mission_acked);
  EXPECT_GE(rig.agent(1).missions_received, 4);  // still resent
  EXPECT_TRUE(rig.logged("refused ack: ack_t from 1 on AERIE_ACK: unsigned"));
  EXPECT_TRUE(rig.logged("refused ack: ack_t from 1 on AERIE_ACK: signature does not verify"));
  EXPECT_TRUE(rig.logged("refused ack: ack_t from 2 on AERIE_ACK: agent 2 speaks for agent 1"));
  EXPECT_EQ(rig.manager.refused_messages(), 3u);
}

}  // namespace
}  // namespace aerie::mission_test
