// Whole missions in lockstep: the real ground station's mission manager plans the MBZIRC arena
// with coverage/ and sends the missions; real agents on simulated MAVs take off, explore their
// regions and land. Only the test reads ground truth.
#include <gtest/gtest.h>

#include <cstdio>

#include "aerie_msgs/mission_state_t.hpp"
#include "coverage/arena.hpp"
#include "coverage/flight_time.hpp"
#include "groundstation/fleet_config.hpp"
#include "sil/lockstep_mission.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::mission_state_t;

const char* const kArena = AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml";
const char* const kFleet = AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml";

// These missions fly the region once and land (trial.max_passes 1); the trial's end is
// tests/agent/delivery/delivery_flight_test.cpp's.
// One pass over the region and land; the exploration flight alone (no picks: the Challenge 3
// pick and delivery have their own flight tests).
sil::LockstepMissionOptions no_picks() {
  sil::LockstepMissionOptions o;
  o.agent.targets.enabled = false;
  return o;
}
sil::LockstepMissionOptions one_pass() {
  sil::LockstepMissionOptions o = no_picks();
  o.agent.trial.max_passes = 1;
  return o;
}

sim::Scenario scenario(int mavs) {
  sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.mavs.resize(static_cast<std::size_t>(mavs));
  return s;
}

// Lands within `tolerance` [m] (horizontal, true position) of its launch point; returns the miss.
double expect_landed_at_launch(sil::LockstepMission& fleet, int id, double tolerance) {
  const sim::MavState* m = fleet.world().mav(id);
  const auto& mission = fleet.agent(id).mission();
  if (m == nullptr || !mission) {
    ADD_FAILURE() << "agent " << id << " has no MAV or no mission";
    return 0;
  }
  EXPECT_EQ(fleet.agent(id).state(), mission_state_t::LANDED) << "agent " << id;
  EXPECT_TRUE(m->on_ground) << "agent " << id;
  EXPECT_FALSE(m->armed) << "agent " << id;
  const double miss =
      std::hypot(m->position.x() - mission->launch.x, m->position.y() - mission->launch.y);
  EXPECT_LT(miss, tolerance) << "agent " << id;
  return miss;
}

TEST(FleetFlight, OneMavFliesTheWholeMbzircArena) {
  sil::LockstepMission fleet(scenario(1), one_pass());
  FleetConfig cfg = load_fleet(kFleet);
  cfg.agents.resize(1);
  cfg.agents[0].altitude_m = 5;
  fleet.start_ground_station(coverage::load_arena(kArena), cfg);
  // Tracking: the true position against the reference the controller was given, while exploring.
  double track_sq = 0;
  long track_n = 0;
  TimerHandle tracking = fleet.executor().every(100ms, [&] {
    const auto& sp = fleet.agent(1).last_setpoint();
    if (!sp || fleet.agent(1).state() != mission_state_t::EXPLORE) return;
    track_sq += (fleet.world().mavs()[0].position - sp->position).squaredNorm();
    ++track_n;
  });
  ASSERT_TRUE(fleet.run_until_landed(20min));
  const double tracking_rmse = std::sqrt(track_sq / std::max(track_n, 1L));
  const double miss = expect_landed_at_launch(fleet, 1, 0.3);
  AgentNode& a = fleet.agent(1);
  ASSERT_TRUE(a.explore_started() && a.explore_finished());
  const double flown = to_seconds(*a.explore_finished() - *a.explore_started());
  const coverage::AgentPlan& plan = fleet.plan()->agents.at(0);
  const sil::MissionScore score = fleet.score();
  std::printf(
      "one MAV, MBZIRC arena at 5 m, 2 m/s, 4 m/s^2: exploration %.1f s (paper: under 300 s); "
      "planner: path %.1f s (sweeps %.1f s); position RMSE %.3f m; tracking RMSE %.3f m; "
      "distance %.1f m; landed %.2f m from launch\n",
      flown, plan.time_s, plan.sweep_time_s, score.agents.at(0).position_rmse_m, tracking_rmse,
      score.agents.at(0).distance_m, miss);
  EXPECT_LT(tracking_rmse, 0.15);
  ::testing::Test::RecordProperty("exploration_s", std::to_string(flown));
  EXPECT_LT(flown, 1.25 * plan.time_s);
  EXPECT_EQ(fleet.count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
  EXPECT_EQ(a.navigator().waypoint_index(), a.navigator().waypoint_count());
}

TEST(FleetFlight, ThreeMavsFinishTheirRegionsWhenTheGroundStationDies) {
  sil::LockstepMission fleet(scenario(3), one_pass());
  fleet.start_ground_station(coverage::load_arena(kArena), load_fleet(kFleet));
  while (!fleet.started_at() && fleet.executor().now() < Time{} + 5min)
    fleet.executor().run_for(1s);
  ASSERT_TRUE(fleet.started_at());
  fleet.executor().run_until(*fleet.started_at() + 60s);
  for (int id = 1; id <= 3; ++id)
    EXPECT_EQ(fleet.agent(id).state(), mission_state_t::EXPLORE) << "agent " << id;
  fleet.kill_ground_station();
  ASSERT_TRUE(fleet.run_until_landed(15min));
  const sil::MissionScore score = fleet.score();
  // Corrections die with the ground station (it relays them): the fix falls to float, then
  // single, and the agents fly on visual-inertial odometry with degraded GNSS; they still land
  // within a metre of their launch points (RTK keeps the one-MAV case above within 0.3 m).
  for (int id = 1; id <= 3; ++id) {
    const double miss = expect_landed_at_launch(fleet, id, 1.0);
    EXPECT_TRUE(fleet.agent(id).fallback()) << "agent " << id;
    EXPECT_EQ(fleet.agent(id).navigator().waypoint_index(),
              fleet.agent(id).navigator().waypoint_count())
        << "agent " << id;
    std::printf(
        "agent %d: position RMSE %.3f m, distance %.1f m, explored %.1f s, landed %.2f m from "
        "launch\n",
        id, score.agents.at(static_cast<std::size_t>(id - 1)).position_rmse_m,
        score.agents.at(static_cast<std::size_t>(id - 1)).distance_m,
        to_seconds(*fleet.agent(id).explore_finished() - *fleet.agent(id).explore_started()), miss);
  }
  std::printf("three MAVs, ground station killed 60 s after START: min separation %.2f m\n",
              score.min_separation_m);
  EXPECT_GE(score.min_separation_m, 2.0);
  EXPECT_EQ(fleet.count_events(aerie_msgs::sim_event_kind_t::COLLISION), 0);
  EXPECT_EQ(fleet.count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
}

}  // namespace
}  // namespace aerie

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::command_kind_t;
using aerie_msgs::mission_state_t;

// Runs until `id` is in `state` (true) or `limit` passes.
bool run_until_state(sil::LockstepMission& m, int id, std::int8_t state, Duration limit) {
  const Time end = m.executor().now() + limit;
  while (m.executor().now() < end && m.agent(id).state() != state) m.executor().run_for(100ms);
  return m.agent(id).state() == state;
}

TEST(FleetFlight, OperatorCommandsPauseResumeReturnAbortAndLand) {
  sil::LockstepMission fleet(scenario(2), no_picks());
  FleetConfig cfg = load_fleet(kFleet);
  cfg.agents.resize(2);
  fleet.start_ground_station(coverage::load_arena(kArena), cfg);
  while (!fleet.started_at() && fleet.executor().now() < Time{} + 2min)
    fleet.executor().run_for(1s);
  ASSERT_TRUE(fleet.started_at());
  fleet.executor().run_until(*fleet.started_at() + 40s);
  ASSERT_EQ(fleet.agent(1).state(), mission_state_t::EXPLORE);
  MissionManager& gs = *fleet.manager();

  // PAUSE: agent 1 holds where it is; RESUME: it goes on from the waypoint it was flying to.
  gs.command(1, command_kind_t::PAUSE);
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::PAUSE, 2s));
  const std::size_t paused_at = fleet.agent(1).navigator().waypoint_index();
  fleet.executor().run_for(2s);  // brakes
  const Eigen::Vector3d held = fleet.world().mav(1)->position;
  fleet.executor().run_for(10s);
  EXPECT_LT((fleet.world().mav(1)->position - held).norm(), 0.3);
  gs.command(1, command_kind_t::RESUME);
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::EXPLORE, 2s));
  EXPECT_EQ(fleet.agent(1).navigator().waypoint_index(), paused_at);
  fleet.executor().run_for(20s);
  EXPECT_GT((fleet.world().mav(1)->position - held).norm(), 5.0);

  // RETURN: agent 1 flies home and lands at its launch point.
  gs.command(1, command_kind_t::RETURN_TO_LAUNCH);
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::RETURN, 2s));
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::LANDED, 3min));
  expect_landed_at_launch(fleet, 1, 0.3);

  // ABORT: agent 2 climbs to the safe altitude and holds; LAND: it lands where it is.
  ASSERT_EQ(fleet.agent(2).state(), mission_state_t::EXPLORE);
  gs.command(2, command_kind_t::ABORT);
  ASSERT_TRUE(run_until_state(fleet, 2, mission_state_t::ABORT, 2s));
  fleet.executor().run_for(15s);
  const sim::MavState& m2 = *fleet.world().mav(2);
  EXPECT_GT(m2.position.z(), AgentConfig{}.safe_altitude_m - 0.3);
  EXPECT_LT(m2.velocity.norm(), 0.3);
  const Eigen::Vector2d above = m2.position.head<2>();
  gs.command(2, command_kind_t::LAND);
  ASSERT_TRUE(run_until_state(fleet, 2, mission_state_t::LANDED, 2min));
  EXPECT_LT((fleet.world().mav(2)->position.head<2>() - above).norm(), 0.5);
  EXPECT_TRUE(fleet.world().mav(2)->on_ground);
  // A refused command is acknowledged with the table's reason.
  gs.command(2, command_kind_t::RESUME);
  fleet.executor().run_for(1s);
  EXPECT_EQ(fleet.agent(2).detail(), "refused RESUME in LANDED");
  EXPECT_EQ(fleet.count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
  EXPECT_EQ(fleet.count_events(aerie_msgs::sim_event_kind_t::COLLISION), 0);
}

TEST(FleetFlight, LowBatteryReturnsHomeAndLands) {
  sim::Scenario s = scenario(1);
  s.battery.initial_charge = 0.18;  // a few minutes of flight above the 15 % threshold
  sil::LockstepMission fleet(s, no_picks());
  FleetConfig cfg = load_fleet(kFleet);
  cfg.agents.resize(1);
  fleet.start_ground_station(coverage::load_arena(kArena), cfg);
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::EXPLORE, 2min));
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::RETURN, 10min));
  EXPECT_LT(fleet.agent(1).navigator().waypoint_index(),
            fleet.agent(1).navigator().waypoint_count());
  ASSERT_TRUE(run_until_state(fleet, 1, mission_state_t::LANDED, 3min));
  expect_landed_at_launch(fleet, 1, 0.3);
  EXPECT_EQ(fleet.count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
  // On the ground with a battery this low, START is refused with the reason.
  fleet.executor().run_for(10s);
  fleet.manager()->command(1, command_kind_t::START);
  fleet.executor().run_for(1s);
  EXPECT_EQ(fleet.agent(1).state(), mission_state_t::LANDED);
}

}  // namespace
}  // namespace aerie
