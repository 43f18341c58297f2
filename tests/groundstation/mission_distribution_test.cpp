// Missions: re-sent until acknowledged, then no more; what a mission carries.
#include "groundstation/mission_distribution.hpp"

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(MissionManager, MissionsAreResentUntilAckedThenStop) {
  Rig rig;
  rig.agent(2).ack_missions = false;
  rig.manager.start();
  rig.ex.run_for(4500ms);
  EXPECT_EQ(rig.agent(1).missions_received, 1);
  EXPECT_EQ(rig.agent(3).missions_received, 1);
  EXPECT_EQ(rig.agent(2).missions_received, 5);  // t = 0, 1, 2, 3, 4 s
  EXPECT_FALSE(rig.manager.missions().at(2).mission_acked);
  rig.agent(2).ack_missions = true;
  rig.ex.run_for(1s);  // the send at 5 s is acked
  EXPECT_TRUE(rig.manager.missions().at(2).mission_acked);
  const int received = rig.agent(2).missions_received;
  rig.ex.run_for(10s);
  EXPECT_EQ(rig.agent(2).missions_received, received);
  EXPECT_TRUE(rig.logged("acknowledged by agent 2 after 6 send(s)"));
  // The mission carries the arena, the agent's regions, launch, altitude and its path.
  const aerie_msgs::mission_t& m = rig.agent(1).mission;
  const auto& plan = *rig.manager.missions().at(1).plan;
  EXPECT_EQ(m.num_regions, static_cast<int>(plan.regions.size()));
  EXPECT_EQ(m.num_waypoints, static_cast<int>(plan.path.size()));
  EXPECT_DOUBLE_EQ(m.waypoints.front().position.z, plan.altitude_m);
  EXPECT_DOUBLE_EQ(m.altitude, 5.0);
  EXPECT_EQ(m.arena.num_keepouts, 2);
  EXPECT_GT(m.arena.dropping_zone.num_points, 2);
  // Mission ids are unique and increasing.
  EXPECT_LT(rig.agent(1).mission.mission_id, rig.agent(2).mission.mission_id);
  EXPECT_LT(rig.agent(2).mission.mission_id, rig.agent(3).mission.mission_id);
}

}  // namespace
}  // namespace aerie::mission_test
