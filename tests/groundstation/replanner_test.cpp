// Re-planning after a loss: a silent exploring agent's remainder shared among the others
// (coverage of flown plus new swaths >= 0.995); nothing when re-planning is off or the lost agent
// was not exploring.
#include "groundstation/replanner.hpp"

#include <cmath>
#include <cstdio>

#include "coverage/coverage_check.hpp"
#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

// Agents 1 and 3 have flown a third of their paths, agent 2 half of its, all exploring; then
// agent 2 goes silent.
void fly_and_lose_agent_2(Rig& rig) {
  rig.manager.start();
  rig.ex.run_for(1500ms);
  for (int id = 1; id <= 3; ++id) {
    TestAgent& a = rig.agent(id);
    a.state = mission_state_t::EXPLORE;
    a.waypoint_index = id == 2 ? a.mission.num_waypoints / 2 : a.mission.num_waypoints / 3;
  }
  rig.ex.run_for(2s);
  rig.agent(2).silent = true;
}

TEST(MissionManager, SilentAgentIsLostAfter3sAndItsRemainderReplanned) {
  Rig rig;
  fly_and_lose_agent_2(rig);
  const Time silent_at = rig.ex.now();
  const std::int64_t old1 = rig.agent(1).mission.mission_id;
  // Agent 2's last status was at ~3.02 s: lost 3 s after that, not before.
  rig.ex.run_until(silent_at + 2400ms);
  EXPECT_EQ(rig.manager.registry().link(2), LinkState::kUp);
  rig.ex.run_until(silent_at + 3000ms);
  EXPECT_EQ(rig.manager.registry().link(2), LinkState::kLost);
  EXPECT_EQ(rig.manager.replans(), 1);
  rig.ex.run_for(500ms);
  EXPECT_GT(rig.agent(1).mission.mission_id, old1);
  EXPECT_TRUE(rig.manager.missions().at(1).mission_acked);
  EXPECT_TRUE(rig.manager.missions().at(3).mission_acked);
  EXPECT_TRUE(rig.logged("agent 2 lost"));
  EXPECT_TRUE(rig.logged("re-planned after losing agent 2"));

  // Flown (estimated from the reported waypoint indices) plus the new missions, as the agents
  // received them, cover the free area.
  std::vector<coverage::Swath> all = rig.manager.flown_swaths();
  for (int id : {1, 3}) {
    const aerie_msgs::mission_t& m = rig.agent(id).mission;
    const coverage::AgentPlan& p = *rig.manager.missions().at(id).plan;
    for (int i = 1; i < m.num_waypoints; ++i) {
      const auto& a = m.waypoints[static_cast<std::size_t>(i - 1)].position;
      const auto& b = m.waypoints[static_cast<std::size_t>(i)].position;
      all.push_back(coverage::Swath{{a.x, a.y}, {b.x, b.y}, p.swath_m, p.footprint_length_m});
    }
  }
  const double ratio = coverage::coverage_ratio(rig.manager.initial_plan()->area, all);
  EXPECT_GE(ratio, 0.995);
  std::printf("coverage of flown + re-planned swaths: %.5f\n", ratio);
  // Without the new missions the flown part alone is far from complete.
  EXPECT_LT(coverage::coverage_ratio(rig.manager.initial_plan()->area, rig.manager.flown_swaths()),
            0.8);

  rig.view.rebuild();
  const auto snap = rig.view.snapshot();
  EXPECT_EQ(snap->mav(2)->link, LinkState::kLost);
  EXPECT_EQ(snap->totals.lost, 1);
  EXPECT_EQ(snap->totals.replans, 1);
}

TEST(MissionManager, AStartFarOutsideTheArenaIsRefusedAndSaidSo) {
  Rig rig;
  rig.agent(3).position_override = aerie_msgs::vec3_t{5000, 0, 5};
  fly_and_lose_agent_2(rig);
  rig.ex.run_for(4s);
  EXPECT_EQ(rig.manager.replans(), 1);
  EXPECT_TRUE(
      rig.logged("agent 3's odometry is not used as its re-plan start: (5000.0, 0.0) m "
                 "lies more than 50 m outside the arena"));
  // Agent 3 starts from its reported progress: its new path begins inside the arena.
  const coverage::AgentPlan& p = *rig.manager.missions().at(3).plan;
  ASSERT_FALSE(p.path.empty());
  EXPECT_LT(std::abs(p.path.front().x()), 100.0);
}

TEST(MissionManager, ReplanningOffSendsNoNewMissions) {
  Rig rig(/*replan=*/false);
  fly_and_lose_agent_2(rig);
  const int before1 = rig.agent(1).missions_received;
  const int before3 = rig.agent(3).missions_received;
  rig.ex.run_for(10s);
  EXPECT_EQ(rig.manager.registry().link(2), LinkState::kLost);
  EXPECT_EQ(rig.manager.replans(), 0);
  EXPECT_EQ(rig.agent(1).missions_received, before1);
  EXPECT_EQ(rig.agent(3).missions_received, before3);
  EXPECT_TRUE(rig.logged("re-planning is disabled"));
}

TEST(MissionManager, AgentLostWhileNotExploringIsNotReplanned) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(2s);
  rig.agent(1).silent = true;
  rig.ex.run_for(5s);
  EXPECT_EQ(rig.manager.registry().link(1), LinkState::kLost);
  EXPECT_EQ(rig.manager.replans(), 0);
  EXPECT_TRUE(rig.logged("agent 1 was not exploring: no re-plan"));
}

}  // namespace
}  // namespace aerie::mission_test
