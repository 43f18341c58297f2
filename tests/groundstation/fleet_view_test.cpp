// The fleet view: the agents' own state names, immutable snapshots, the relay's health, agents
// outside any fleet file, undecodable messages counted.
#include "groundstation/fleet_view.hpp"

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

TEST(FleetView, ShowsTheStateNamesAgentsReport) {
  Rig rig;
  rig.manager.start();
  rig.agent(1).state = mission_state_t::EXPLORE;
  rig.agent(2).state = mission_state_t::PICKUP;
  rig.agent(3).estimator = aerie_msgs::estimator_health_t::DEGRADED;
  rig.ex.run_for(2s);
  const auto snap = rig.view.snapshot();
  ASSERT_EQ(snap->mavs.size(), 3u);
  EXPECT_EQ(snap->mav(1)->mission_state, "EXPLORE");
  EXPECT_EQ(snap->mav(2)->mission_state, "PICKUP");
  EXPECT_EQ(snap->mav(3)->mission_state, "IDLE");
  EXPECT_EQ(snap->mav(3)->estimator_health, "DEGRADED");
  EXPECT_EQ(snap->mav(1)->rtk_fix, "FIXED");
  EXPECT_EQ(snap->mav(1)->link, LinkState::kUp);
  EXPECT_TRUE(snap->mav(1)->mission_acked);
  EXPECT_EQ(snap->mav(1)->waypoint_count, rig.agent(1).mission.num_waypoints);
  EXPECT_TRUE(snap->mav(1)->has_odometry);
  EXPECT_EQ(snap->totals.exploring, 1);
  EXPECT_EQ(snap->totals.missions_acked, 3);
  EXPECT_TRUE(rig.logged("agent 2 state (none) -> PICKUP"));
  EXPECT_TRUE(rig.logged("agent 3 estimator DEGRADED"));
  // Snapshots are immutable: an old one does not change when the view moves on.
  rig.agent(1).state = mission_state_t::RETURN;
  rig.ex.run_for(2s);
  EXPECT_EQ(snap->mav(1)->mission_state, "EXPLORE");
  EXPECT_EQ(rig.view.snapshot()->mav(1)->mission_state, "RETURN");
  EXPECT_TRUE(rig.logged("agent 1 state EXPLORE -> RETURN"));
  EXPECT_FALSE(rig.view.snapshot()->summary().empty());
}

TEST(FleetView, ShowsRelayHealthAndAgentsOutsideTheFleet) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  EventLog log;
  RtcmRelayHealth health;
  health.source.url = "tcp://127.0.0.1:2101";
  health.lcm.frames = 42;
  Verifier verifier(roster());
  FleetView view(bus, ex, log, verifier, nullptr, nullptr, nullptr, [&] { return health; });
  TestAgent a(bus, ex, 3);
  a.state = mission_state_t::TAKEOFF;
  ex.run_for(1500ms);
  auto snap = view.snapshot();
  ASSERT_TRUE(snap->rtk.has_value());
  EXPECT_EQ(snap->rtk->lcm.frames, 42u);
  ASSERT_NE(snap->mav(3), nullptr);
  EXPECT_EQ(snap->mav(3)->link, LinkState::kUp);
  EXPECT_EQ(snap->mav(3)->mission_state, "TAKEOFF");
  const std::vector<std::uint8_t> garbage = {1, 2, 3};
  bus.publish(channels::kAgentStatus, garbage);
  a.silent = true;
  ex.run_for(4s);
  EXPECT_EQ(view.snapshot()->totals.refused_messages, 1u);
  const auto& events = view.snapshot()->events;
  EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const Event& e) {
    return e.text == "1 undecodable status/odometry/heartbeat message(s) refused";
  }));
  EXPECT_NE(events.back().text.find("agent 3 lost"), std::string::npos) << events.back().text;
  EXPECT_EQ(view.snapshot()->mav(3)->link, LinkState::kLost);
  EXPECT_GT(*view.snapshot()->mav(3)->link_age_s, 3.0);
}

TEST(FleetView, ShowsTheMavsOfItsFleetBeforeTheyAreHeard) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  EventLog log;
  Verifier verifier(roster());
  FleetViewOptions options;
  options.fleet = {1, 2};
  FleetView view(bus, ex, log, verifier, nullptr, nullptr, nullptr, {}, options);
  TestAgent a(bus, ex, 2);
  TestAgent outsider(bus, ex, 3);
  ex.run_for(1500ms);
  const auto snap = view.snapshot();
  ASSERT_EQ(snap->mavs.size(), 2u);
  EXPECT_EQ(snap->mav(1)->link, LinkState::kNeverHeard);
  EXPECT_EQ(snap->mav(2)->link, LinkState::kUp);
  EXPECT_EQ(snap->mav(3), nullptr);
}

}  // namespace
}  // namespace aerie::mission_test
