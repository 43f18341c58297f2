// The console's model on the bus beside a real ground station's mission manager and fleet view
// (tests/groundstation's Rig: in-process bus, lockstep, real signing): the same rows as the
// ground station's own fleet view, the missions it sends with their arena, trails, the relay's
// health, object reports, the ground station's heartbeat; forged missions refused.
#include "console/console_model.hpp"

#include "groundstation/rtcm_relay_core.hpp"
#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::console {
namespace {

using namespace aerie::mission_test;

ConsoleModelOptions fleet_of_three() {
  ConsoleModelOptions o;
  o.fleet = {1, 2, 3};
  return o;
}

TEST(ConsoleModel, AgreesWithTheGroundStationsFleetView) {
  Rig rig;
  ConsoleModel model(rig.bus, rig.ex, roster(), fleet_of_three());
  // Before a MAV is heard it is there (the fleet file's), never heard.
  rig.agent(2).silent = true;
  rig.ex.run_for(300ms);
  ASSERT_EQ(model.fleet()->mavs.size(), 3u);
  EXPECT_EQ(model.fleet()->mav(2)->link, LinkState::kNeverHeard);
  EXPECT_EQ(model.fleet()->mav(1)->link, LinkState::kUp);
  rig.agent(2).silent = false;
  rig.manager.start();
  rig.agent(1).state = mission_state_t::EXPLORE;
  rig.agent(2).estimator = aerie_msgs::estimator_health_t::DEGRADED;
  rig.ex.run_for(3s);
  const auto mine = model.fleet();
  const auto theirs = rig.view.snapshot();
  ASSERT_EQ(mine->mavs.size(), theirs->mavs.size());
  for (std::size_t i = 0; i < mine->mavs.size(); ++i) {
    const MavView& a = mine->mavs[i];
    const MavView& b = theirs->mavs[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.link, b.link);
    EXPECT_EQ(a.mission_state, b.mission_state);
    EXPECT_EQ(a.mission_id, b.mission_id);
    EXPECT_EQ(a.estimator_health, b.estimator_health);
    EXPECT_EQ(a.battery_remaining, b.battery_remaining);
    EXPECT_EQ(a.waypoint_count, b.waypoint_count);
    EXPECT_EQ(a.position, b.position);
  }
  EXPECT_EQ(mine->mav(1)->mission_state, "EXPLORE");
  EXPECT_EQ(mine->mav(2)->estimator_health, "DEGRADED");

  // The missions the ground station sent, with their arena.
  ASSERT_EQ(model.missions().size(), 3u);
  for (const auto& [id, track] : rig.manager.missions()) {
    const MissionView& m = model.missions().at(id);
    EXPECT_EQ(m.mission_id, track.mission_id);
    ASSERT_TRUE(track.plan.has_value());
    EXPECT_EQ(m.path.size(), track.plan->path.size());
    EXPECT_EQ(m.regions.size(), track.plan->regions.size());
  }
  ASSERT_TRUE(model.arena().has_value());
  EXPECT_EQ(model.arena()->boundary.size(), rig.manager.arena().boundary.outer.size());
  EXPECT_EQ(model.arena()->keepouts.size(), rig.manager.arena().keepouts.size());
  // Re-sends of one mission are one event.
  std::size_t mission_events = 0;
  for (const Event& e : model.log().events())
    if (e.text.starts_with("mission ")) ++mission_events;
  EXPECT_EQ(mission_events, 3u);
}

TEST(ConsoleModel, KeepsTrailsObjectsRelayHealthAndTheGroundStationsHeartbeat) {
  Rig rig;
  ConsoleModel model(rig.bus, rig.ex, roster(), fleet_of_three());
  HeartbeatNode gs_beat(rig.bus, rig.ex, rig.gs_signer,
                        aerie_msgs::heartbeat_t::ROLE_GROUND_STATION);
  RtcmRelayHealth health;
  health.source.url = "tcp://10.0.0.2:2101";
  health.source.state = RtcmSourceState::kConnected;
  health.source.last_frame_age = 500ms;
  health.lcm.frames = 17;
  RtcmHealthPublisher rtk(rig.bus, rig.ex, [&] { return health; });
  rig.manager.start();
  EXPECT_FALSE(model.ground_station_age_s().has_value());
  EXPECT_FALSE(model.rtk_health_age_s().has_value());
  rig.ex.run_for(2s);
  // MAV 1 flies east 1 m per 200 ms.
  for (int i = 0; i < 10; ++i) {
    rig.agent(1).position_override = aerie_msgs::vec3_t{double(i), 5.0, 5.0};
    rig.ex.run_for(200ms);
  }
  const auto& trail = model.trails().at(1);
  ASSERT_GE(trail.size(), 8u);
  EXPECT_NEAR(trail.back().x(), 9.0, 1.01);
  EXPECT_NEAR(trail.back().y(), 5.0, 1e-9);
  ASSERT_TRUE(model.ground_station_age_s().has_value());
  EXPECT_LE(*model.ground_station_age_s(), 1.0);
  ASSERT_TRUE(model.rtk_health_age_s().has_value());
  const auto snap = model.fleet();
  ASSERT_TRUE(snap->rtk.has_value());
  EXPECT_EQ(snap->rtk->source.url, "tcp://10.0.0.2:2101");
  EXPECT_EQ(snap->rtk->source.state, RtcmSourceState::kConnected);
  EXPECT_EQ(snap->rtk->lcm.frames, 17u);
  // The age grows from when the health was published.
  ASSERT_TRUE(snap->rtk->source.last_frame_age.has_value());
  EXPECT_GE(*snap->rtk->source.last_frame_age, 500ms);

  // An object report from agent 2, then its pick.
  Publisher<aerie_msgs::object_report_t> reports(
      rig.bus, rig.ex, std::string(channels::kObjectReport), 2, &rig.agent(2).signer);
  aerie_msgs::object_report_t r{};
  r.agent_id = 2;
  r.event = aerie_msgs::object_report_t::DETECTED;
  r.track_id = 4;
  r.color.value = aerie_msgs::object_color_t::GREEN;
  r.position = {3, -2, 0};
  r.confidence = 0.8;
  reports.publish(r);
  rig.ex.run_for(100ms);
  r.event = aerie_msgs::object_report_t::PICKED;
  reports.publish(r);
  rig.ex.run_for(100ms);
  ASSERT_EQ(model.objects().size(), 1u);
  const ObjectView& o = model.objects().at({2, 4});
  EXPECT_EQ(o.event, aerie_msgs::object_report_t::PICKED);
  EXPECT_EQ(o.colour, aerie_msgs::object_color_t::GREEN);
  EXPECT_EQ(o.position, Eigen::Vector2d(3, -2));
  EXPECT_TRUE(std::any_of(
      model.log().events().begin(), model.log().events().end(),
      [](const Event& e) { return e.text == "MAV 2 object 4: PICKED GREEN at (3.0, -2.0)"; }));
}

TEST(ConsoleModel, RefusesMissionsTheGroundStationDidNotSign) {
  Rig rig;
  ConsoleModel model(rig.bus, rig.ex, roster(), fleet_of_three());
  // Agent 1's key, speaking as the ground station on MAV 2's mission channel.
  Signer forger(kGs, simulation_key(1));
  Publisher<aerie_msgs::mission_t> pub(rig.bus, rig.ex, channels::mission(2), kGs, &forger);
  aerie_msgs::mission_t m{};
  m.agent_id = 2;
  m.mission_id = 99;
  m.altitude = 5;
  m.speed = 2;
  m.acceleration = 1;
  pub.publish(m);
  rig.ex.run_for(300ms);
  EXPECT_TRUE(model.missions().empty());
  EXPECT_FALSE(model.arena().has_value());
  EXPECT_EQ(model.refused(), 1u);
}

}  // namespace
}  // namespace aerie::console
