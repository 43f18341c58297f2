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

TEST(MissionManager, AnOperatorsPlanReplacesArenaAndMissionsOfEveryMav) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  const std::int64_t first = rig.agent(1).mission.mission_id;
  ASSERT_TRUE(rig.manager.missions().at(1).mission_acked);

  coverage::Arena arena = rig.manager.arena();
  arena.keepouts.erase(arena.keepouts.begin());  // the operator dropped the first keep-out
  coverage::PlanParams params = rig.manager.fleet().params;
  params.overlap = 0.4;
  const auto specs = agent_specs(rig.manager.fleet(), arena);
  const coverage::Plan plan = coverage::plan_coverage(arena, specs, params);

  // A plan that leaves a fleet MAV out, or names one the fleet does not have, changes nothing.
  coverage::Plan partial = plan;
  partial.agents.pop_back();
  EXPECT_THROW(rig.manager.replace_plan(arena, params, partial), std::invalid_argument);
  coverage::Plan stranger = plan;
  stranger.agents.back().id = 9;
  EXPECT_THROW(rig.manager.replace_plan(arena, params, stranger), std::invalid_argument);
  EXPECT_EQ(rig.manager.arena().keepouts.size(), 2u);
  EXPECT_EQ(rig.manager.missions().at(1).mission_id, first);

  rig.manager.replace_plan(arena, params, plan);
  rig.ex.run_for(1500ms);
  EXPECT_EQ(rig.manager.arena().keepouts.size(), 1u);
  EXPECT_DOUBLE_EQ(rig.manager.fleet().params.overlap, 0.4);
  EXPECT_DOUBLE_EQ(rig.manager.initial_plan()->makespan_s, plan.makespan_s);
  for (int id = 1; id <= 3; ++id) {
    const MissionTrack& t = rig.manager.missions().at(id);
    EXPECT_GT(t.mission_id, first) << id;
    EXPECT_TRUE(t.mission_acked) << id;
    EXPECT_EQ(rig.agent(id).mission.mission_id, t.mission_id) << id;
    EXPECT_EQ(rig.agent(id).mission.arena.num_keepouts, 1) << id;
  }
  EXPECT_TRUE(rig.logged("new plan from the operator"));
}

}  // namespace
}  // namespace aerie::mission_test
