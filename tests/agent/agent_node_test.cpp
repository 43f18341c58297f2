// The agent node's talk with the fleet, in lockstep on the simulator rig with real signing: what
// it accepts, refuses and acknowledges, its telemetry rates, duplicate corrections, and the
// autonomous fallback when the ground station falls silent.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "protocol/channels.hpp"
#include "protocol/simulation_keys.hpp"
#include "sil/lockstep_mission.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::command_kind_t;
using aerie_msgs::mission_state_t;
constexpr std::int32_t kGroundStation = aerie_msgs::header_t::GROUND_STATION;

sim::Scenario one_mav() {
  sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.mavs.resize(1);
  return s;
}

// A hand-driven ground station: signs what it sends, collects the acks.
struct Operator {
  Operator(Bus& bus, LockstepExecutor& ex, int agent)
      : signer(kGroundStation, simulation_key(kGroundStation)),
        mission_pub(bus, ex, channels::mission(agent), kGroundStation, &signer),
        command_pub(bus, ex, std::string(channels::kCommand), kGroundStation, &signer),
        unsigned_pub(bus, ex, std::string(channels::kCommand), kGroundStation) {
    ack_sub = subscribe<aerie_msgs::ack_t>(
        bus, std::string(channels::kAck),
        [this](const aerie_msgs::ack_t& a, std::string_view) { acks.push_back(a); });
  }
  aerie_msgs::mission_t mission(const LocalFrame& frame, std::int64_t id) const {
    aerie_msgs::mission_t m{};
    m.agent_id = 1;
    m.mission_id = id;
    m.arena.origin_latitude = frame.origin().latitude_deg;
    m.arena.origin_longitude = frame.origin().longitude_deg;
    m.arena.origin_height = frame.origin().height_m;
    m.launch.x = -41;
    m.launch.y = -3;
    m.altitude = 5;
    m.speed = 2;
    m.acceleration = 4;
    for (double x : {-35.0, -25.0}) {
      aerie_msgs::waypoint_t w{};
      w.position.x = x;
      w.position.y = -3;
      w.position.z = 5;
      w.yaw = std::nan("");
      m.waypoints.push_back(w);
    }
    m.num_waypoints = static_cast<std::int32_t>(m.waypoints.size());
    return m;
  }
  void command(std::int64_t id, std::int8_t kind, bool sign = true) {
    aerie_msgs::command_t c{};
    c.target = 1;
    c.command_id = id;
    c.kind.value = kind;
    (sign ? command_pub : unsigned_pub).publish(c);
  }
  const aerie_msgs::ack_t* ack_for(std::int8_t subject, std::int64_t ref) const {
    const aerie_msgs::ack_t* found = nullptr;
    for (const auto& a : acks)
      if (a.subject == subject && a.ref_id == ref) found = &a;
    return found;
  }

  Signer signer;
  Publisher<aerie_msgs::mission_t> mission_pub;
  Publisher<aerie_msgs::command_t> command_pub, unsigned_pub;
  std::vector<aerie_msgs::ack_t> acks;
  Subscription ack_sub;
};

TEST(AgentNode, AcceptsRefusesAndAcknowledgesWithReasons) {
  sil::LockstepMission fleet(one_mav());
  Operator op(fleet.bus(), fleet.executor(), 1);
  fleet.executor().run_for(1s);
  constexpr auto kMission = aerie_msgs::ack_t::SUBJECT_MISSION;
  constexpr auto kCommand = aerie_msgs::ack_t::SUBJECT_COMMAND;

  op.command(1, command_kind_t::START);
  fleet.executor().run_for(100ms);
  ASSERT_NE(op.ack_for(kCommand, 1), nullptr);
  EXPECT_FALSE(op.ack_for(kCommand, 1)->accepted);
  EXPECT_EQ(op.ack_for(kCommand, 1)->reason, "no mission on board");

  LocalFrame elsewhere({24.5, 54.6031, 0});
  aerie_msgs::mission_t m = op.mission(elsewhere, 10);
  op.mission_pub.publish(m);
  m = op.mission(fleet.world().frame(), 11);
  m.waypoints[1].position.x = std::nan("");
  op.mission_pub.publish(m);
  m = op.mission(fleet.world().frame(), 12);
  m.start_index = 5;
  op.mission_pub.publish(m);
  fleet.executor().run_for(100ms);
  ASSERT_NE(op.ack_for(kMission, 10), nullptr);
  EXPECT_NE(op.ack_for(kMission, 10)->reason.find("arena origin"), std::string::npos);
  // Missions whose content is invalid never reach the agent (message_checks.hpp): dropped at
  // reception, counted, not acknowledged.
  EXPECT_EQ(op.ack_for(kMission, 11), nullptr);
  EXPECT_EQ(op.ack_for(kMission, 12), nullptr);
  EXPECT_EQ(fleet.agent(1).link().stats().drops.invalid, 2u);
  EXPECT_FALSE(fleet.agent(1).mission().has_value());

  m = op.mission(fleet.world().frame(), 20);
  op.mission_pub.publish(m);
  op.mission_pub.publish(m);  // a re-send: acknowledged again, applied once
  fleet.executor().run_for(100ms);
  ASSERT_TRUE(fleet.agent(1).mission().has_value());
  EXPECT_EQ(fleet.agent(1).mission()->mission_id, 20);
  int acks20 = 0;
  for (const auto& a : op.acks) acks20 += a.subject == kMission && a.ref_id == 20 && a.accepted;
  EXPECT_EQ(acks20, 2);
  EXPECT_EQ(fleet.agent(1).link().stats().duplicates, 1u);
  for (const auto& a : op.acks) EXPECT_EQ(a.header.sender, 1);
  Verifier verifier(fleet.roster());
  for (const auto& a : op.acks) EXPECT_TRUE(verifier.verify(a, channels::kAck, std::nullopt).ok());

  // No corrections have flowed: the estimator cannot pass its pre-flight check.
  op.command(2, command_kind_t::START);
  // Unsigned: never reaches the agent, never acknowledged.
  op.command(3, command_kind_t::START, /*sign=*/false);
  // A transition the table refuses.
  op.command(4, command_kind_t::RESUME);
  fleet.executor().run_for(100ms);
  ASSERT_NE(op.ack_for(kCommand, 2), nullptr);
  EXPECT_FALSE(op.ack_for(kCommand, 2)->accepted);
  EXPECT_EQ(op.ack_for(kCommand, 2)->reason.rfind("pre-flight check: ", 0), 0u)
      << op.ack_for(kCommand, 2)->reason;
  EXPECT_EQ(op.ack_for(kCommand, 3), nullptr);
  EXPECT_EQ(fleet.agent(1).link().stats().drops.unauthenticated, 1u);
  ASSERT_NE(op.ack_for(kCommand, 4), nullptr);
  EXPECT_FALSE(op.ack_for(kCommand, 4)->accepted);
  EXPECT_NE(op.ack_for(kCommand, 4)->reason.find("IDLE"), std::string::npos);
  EXPECT_EQ(fleet.agent(1).state(), mission_state_t::IDLE);
  EXPECT_FALSE(fleet.world().mavs()[0].armed);
}

TEST(AgentNode, ReportsOdometryAt5HzAndStatusAt1Hz) {
  sil::LockstepMission fleet(one_mav());
  std::map<std::string, int> count;
  std::vector<aerie_msgs::agent_status_t> statuses;
  Subscription odo =
      subscribe<aerie_msgs::odometry_t>(fleet.bus(), std::string(channels::kOdometry),
                                        [&](const aerie_msgs::odometry_t& o, std::string_view) {
                                          if (o.agent_id == 1) ++count["odometry"];
                                        });
  Subscription st = subscribe<aerie_msgs::agent_status_t>(
      fleet.bus(), std::string(channels::kAgentStatus),
      [&](const aerie_msgs::agent_status_t& s, std::string_view) { statuses.push_back(s); });
  fleet.executor().run_for(1s);  // the estimator initialises on the first samples
  count.clear();
  statuses.clear();
  fleet.executor().run_for(20s);
  EXPECT_NEAR(count["odometry"], 100, 1);
  EXPECT_NEAR(static_cast<double>(statuses.size()), 20, 1);
  ASSERT_FALSE(statuses.empty());
  const aerie_msgs::agent_status_t& s = statuses.back();
  EXPECT_EQ(s.agent_id, 1);
  EXPECT_EQ(s.mission_state.value, mission_state_t::IDLE);
  EXPECT_EQ(s.mission_id, 0);
  EXPECT_GT(s.battery_voltage, 15.0);
  EXPECT_GT(s.battery_remaining, 0.8);
  EXPECT_LT(s.rtk_correction_age, 0);   // never received: no ground station
  EXPECT_FALSE(s.autonomous_fallback);  // never heard a ground station: not "fallen back"
}

TEST(AgentNode, PassesEachCorrectionOnceFromTwoLinksAndGetsAFix) {
  sil::LockstepMission fleet(one_mav());
  coverage::Arena arena = coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml");
  FleetConfig cfg = load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml");
  cfg.agents.resize(1);
  fleet.start_ground_station(arena, cfg);
  fleet.executor().run_for(40s);
  const RtcmDedupStats& d = fleet.agent(1).link().rtcm_stats();
  EXPECT_GT(d.passed, 40u);           // 1 Hz observations + 1005 every 5 s
  EXPECT_EQ(d.duplicates, d.passed);  // every frame came on both links
  EXPECT_EQ(fleet.rig().hal(1).rtcm_stats().crc_errors, 0u);
  EXPECT_EQ(fleet.rig().hal(1).fix(), hal::FixType::kFixed);
  EXPECT_TRUE(fleet.agent(1).estimator().preflight().ok)
      << fleet.agent(1).estimator().preflight().reason;
  EXPECT_GE(fleet.agent(1).link().correction_age_s(), 0.0);
  EXPECT_LT(fleet.agent(1).link().correction_age_s(), 1.1);
}

TEST(AgentNode, FallsBackThreeSecondsAfterTheGroundStationGoesSilent) {
  sil::LockstepMission fleet(one_mav());
  coverage::Arena arena = coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml");
  FleetConfig cfg = load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml");
  cfg.agents.resize(1);
  EXPECT_TRUE(fleet.agent(1).fallback());  // nothing heard yet
  fleet.start_ground_station(arena, cfg);
  fleet.executor().run_for(5s);
  EXPECT_FALSE(fleet.agent(1).fallback());
  fleet.kill_ground_station();
  const Time killed = fleet.executor().now();
  while (!fleet.agent(1).fallback() && fleet.executor().now() - killed < 10s)
    fleet.executor().run_for(10ms);
  // The last heartbeat came up to 1 s before the kill; fallback 3 s after it (0.1 s checks).
  const double after = to_seconds(fleet.executor().now() - killed);
  EXPECT_GE(after, 2.0);
  EXPECT_LE(after, 3.2);
  fleet.start_ground_station(arena, cfg);
  fleet.executor().run_for(2s);
  EXPECT_FALSE(fleet.agent(1).fallback());
}

// What the agent hears from the fleet link is authenticated: a heartbeat or RTCM frame not
// signed by the ground station (unsigned, or signed with another node's key) is refused and
// counted, and changes nothing.
TEST(AgentNode, RefusesUnsignedAndForgedGroundStationMessages) {
  sil::LockstepMission fleet(one_mav());
  auto& ex = fleet.executor();
  auto& bus = fleet.bus();
  ex.run_for(1s);
  Publisher<aerie_msgs::heartbeat_t> unsigned_hb(bus, ex, std::string(channels::kHeartbeat),
                                                 kGroundStation);
  const Signer forger(kGroundStation, simulation_key(1));  // agent 1's key, the gs's id
  Publisher<aerie_msgs::heartbeat_t> forged_hb(bus, ex, std::string(channels::kHeartbeat),
                                               kGroundStation, &forger);
  aerie_msgs::heartbeat_t hb{};
  hb.role = aerie_msgs::heartbeat_t::ROLE_GROUND_STATION;
  unsigned_hb.publish(hb);
  forged_hb.publish(hb);
  Publisher<aerie_msgs::rtcm_t> forged_rtcm(bus, ex, std::string(channels::kRtcm), kGroundStation,
                                            &forger);
  aerie_msgs::rtcm_t r{};
  r.relay_seq = std::int64_t{1} << 60;  // would make the de-duplicator drop every real frame
  r.frame = {0xD3, 0x00, 0x00, 0x47, 0xEA, 0x4B};
  r.length = static_cast<std::int32_t>(r.frame.size());
  forged_rtcm.publish(r);
  fleet.agent(1).link().rtcm(r);  // the UDP second link's input
  ex.run_for(100ms);
  const fleet::GroundLink& link = fleet.agent(1).link();
  EXPECT_FALSE(link.ever_heard());
  EXPECT_EQ(link.stats().rtcm_forwarded, 0u);
  EXPECT_EQ(link.rtcm_stats().passed, 0u);
  EXPECT_EQ(link.stats().drops.unauthenticated, 4u);
}

}  // namespace
}  // namespace aerie
