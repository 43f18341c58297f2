// The fleet registry: link states decided once (NEVER_HEARD -> UP -> LOST -> UP) with the 3 s
// loss time-out, listeners told of every change, newest status and odometry kept, agents outside
// the fleet ignored and logged, undecodable and invalid messages counted.
#include "groundstation/fleet_registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

// Agents 1, 2 (the fleet), 3 and 7 are in the roster; each signs with its simulation key.
const Roster& roster() {
  static const Roster r = simulation_roster({1, 2, 3, 7});
  return r;
}

struct RegistryRig {
  LockstepExecutor ex;
  InProcessBus bus{ex};
  EventLog log;
  Verifier verifier{roster()};
  FleetRegistry registry{bus, ex, log, verifier, {1, 2}};
  std::map<int, Signer> signers;
  const Signer* signer(int id) {
    return &signers.try_emplace(id, id, simulation_key(id)).first->second;
  }
  std::vector<std::tuple<int, LinkState, LinkState>> changes;

  RegistryRig() {
    registry.on_link_change(
        [this](int id, LinkState from, LinkState to) { changes.emplace_back(id, from, to); });
  }
  void heartbeat(int id, std::int8_t role = aerie_msgs::heartbeat_t::ROLE_AGENT) {
    Publisher<aerie_msgs::heartbeat_t> pub(bus, ex, std::string(channels::kHeartbeat), id,
                                           signer(id));
    aerie_msgs::heartbeat_t hb{};
    hb.role = role;
    pub.publish(hb);
  }
  void status(int id, std::int8_t state) {
    Publisher<aerie_msgs::agent_status_t> pub(bus, ex, std::string(channels::kAgentStatus), id,
                                              signer(id));
    aerie_msgs::agent_status_t s{};
    s.agent_id = id;
    s.mission_state.value = state;
    pub.publish(s);
  }
  void odometry(int id, double east) {
    Publisher<aerie_msgs::odometry_t> pub(bus, ex, std::string(channels::kOdometry), id,
                                          signer(id));
    aerie_msgs::odometry_t o{};
    o.agent_id = id;
    o.position.x = east;
    o.orientation[0] = 1;
    pub.publish(o);
  }
  bool logged(const std::string& part) const {
    return std::any_of(log.events().begin(), log.events().end(),
                       [&](const Event& e) { return e.text.find(part) != std::string::npos; });
  }
};

TEST(FleetRegistry, LinkIsUpWhenHeardLostAfter3sOfSilenceAndUpAgainWhenHeard) {
  RegistryRig rig;
  EXPECT_EQ(rig.registry.link(1), LinkState::kNeverHeard);
  EXPECT_EQ(rig.registry.link(2), LinkState::kNeverHeard);
  EXPECT_EQ(rig.registry.link(9), LinkState::kNeverHeard);  // never tracked
  rig.heartbeat(1);
  rig.ex.run_for(10ms);
  EXPECT_EQ(rig.registry.link(1), LinkState::kUp);
  EXPECT_TRUE(rig.logged("agent 1 link up"));
  const Time heard = *rig.registry.find(1)->last_heard;
  // Odometry alone does not keep a MAV up.
  for (int i = 0; i < 20; ++i) {
    rig.odometry(1, i);
    rig.ex.run_for(200ms);
  }
  EXPECT_EQ(rig.registry.link(1), LinkState::kLost);
  EXPECT_GE(rig.ex.now() - heard, 3s);
  EXPECT_TRUE(rig.logged("agent 1 lost: nothing heard for 3.0 s (last state no status)"));
  EXPECT_DOUBLE_EQ(rig.registry.find(1)->position.x(), 19);
  rig.status(1, aerie_msgs::mission_state_t::EXPLORE);
  rig.ex.run_for(10ms);
  EXPECT_EQ(rig.registry.link(1), LinkState::kUp);
  const std::vector<std::tuple<int, LinkState, LinkState>> expected = {
      {1, LinkState::kNeverHeard, LinkState::kUp},
      {1, LinkState::kUp, LinkState::kLost},
      {1, LinkState::kLost, LinkState::kUp}};
  EXPECT_EQ(rig.changes, expected);
  EXPECT_EQ(rig.registry.link(2), LinkState::kNeverHeard);
  EXPECT_EQ(name_of(LinkState::kNeverHeard), "NEVER_HEARD");
  EXPECT_EQ(name_of(LinkState::kLost), "LOST");
}

TEST(FleetRegistry, LossIsDecidedWithinOneCheckPeriodAfterTheTimeOut) {
  RegistryRig rig;
  rig.heartbeat(2);
  rig.ex.run_for(1ms);
  const Time heard = rig.ex.now();
  rig.ex.run_until(heard + 2900ms);
  EXPECT_EQ(rig.registry.link(2), LinkState::kUp);
  rig.ex.run_until(heard + 3100ms);
  EXPECT_EQ(rig.registry.link(2), LinkState::kLost);
}

TEST(FleetRegistry, KeepsStatusAndOdometry) {
  RegistryRig rig;
  rig.status(2, aerie_msgs::mission_state_t::TAKEOFF);
  rig.odometry(2, 4.5);
  rig.heartbeat(1, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION);  // an agent posing: refused
  rig.ex.run_for(10ms);
  EXPECT_TRUE(rig.logged("agent 2 state (none) -> TAKEOFF"));
  const TrackedMav* m = rig.registry.find(2);
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->in_fleet);
  EXPECT_EQ(m->link, LinkState::kUp);
  ASSERT_TRUE(m->status.has_value());
  EXPECT_EQ(m->status->mission_state.value, aerie_msgs::mission_state_t::TAKEOFF);
  EXPECT_DOUBLE_EQ(m->position.x(), 4.5);
  EXPECT_TRUE(m->odometry_at.has_value());
  EXPECT_EQ(rig.registry.link(1), LinkState::kNeverHeard);
  rig.status(2, aerie_msgs::mission_state_t::EXPLORE);
  const std::vector<std::uint8_t> garbage = {1, 2, 3};
  rig.bus.publish(channels::kOdometry, garbage);
  rig.ex.run_for(10ms);
  EXPECT_TRUE(rig.logged("agent 2 state TAKEOFF -> EXPLORE"));
  EXPECT_EQ(rig.registry.drops().undecodable, 1u);
  EXPECT_EQ(rig.registry.drops().unauthenticated, 1u);
  EXPECT_EQ(rig.registry.messages(), 3u);  // neither the garbage nor the posing heartbeat
}

TEST(FleetRegistry, NoPhantomMavFromUnsignedOrForgedMessages) {
  RegistryRig rig;
  // Unsigned odometry and a heartbeat of an agent outside the roster, and agent 3 speaking for
  // agent 2: none of them is tracked.
  Publisher<aerie_msgs::odometry_t> unsigned_pub(rig.bus, rig.ex, std::string(channels::kOdometry),
                                                 2);
  aerie_msgs::odometry_t o{};
  o.agent_id = 2;
  o.position.x = 1e3;
  o.orientation[0] = 1;  // valid content: refused for who sent it, not for what it says
  unsigned_pub.publish(o);
  const Signer stranger(9, simulation_key(9));
  Publisher<aerie_msgs::heartbeat_t> hb_pub(rig.bus, rig.ex, std::string(channels::kHeartbeat), 9,
                                            &stranger);
  aerie_msgs::heartbeat_t hb{};
  hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
  hb_pub.publish(hb);
  Publisher<aerie_msgs::odometry_t> as3(rig.bus, rig.ex, std::string(channels::kOdometry), 3,
                                        rig.signer(3));
  as3.publish(o);
  rig.ex.run_for(10ms);
  EXPECT_EQ(rig.registry.find(9), nullptr);
  EXPECT_EQ(rig.registry.find(3), nullptr);
  EXPECT_FALSE(rig.registry.find(2)->odometry_at.has_value());
  EXPECT_EQ(rig.registry.drops().unauthenticated, 3u);
  EXPECT_EQ(rig.registry.messages(), 0u);
}

TEST(FleetRegistry, IgnoresAgentsOutsideTheFleet) {
  RegistryRig rig;
  rig.status(7, aerie_msgs::mission_state_t::EXPLORE);
  rig.odometry(7, 4.5);
  rig.heartbeat(7);
  rig.ex.run_for(10ms);
  EXPECT_EQ(rig.registry.find(7), nullptr);
  EXPECT_EQ(rig.registry.mavs().size(), 2u);
  EXPECT_EQ(rig.registry.ignored(), 3u);
  EXPECT_TRUE(rig.logged("agent 7 is not in the fleet file: ignored"));
  EXPECT_TRUE(rig.changes.empty());
  // A flood of ids is one warning a second, and no state.
  for (int id = 3; id <= 999; ++id) rig.heartbeat(id);
  rig.ex.run_for(10ms);
  EXPECT_EQ(rig.registry.mavs().size(), 2u);
  EXPECT_EQ(rig.log.events().size(), 1u);
}

TEST(FleetRegistry, InvalidOdometryNeverReachesTheRegistry) {
  RegistryRig rig;
  rig.odometry(1, std::numeric_limits<double>::quiet_NaN());
  rig.odometry(2, 1e12);
  rig.ex.run_for(10ms);
  EXPECT_EQ(rig.registry.drops().invalid, 2u);
  EXPECT_FALSE(rig.registry.find(1)->odometry_at.has_value());
  EXPECT_FALSE(rig.registry.find(2)->odometry_at.has_value());
  rig.odometry(2, 12);
  rig.ex.run_for(10ms);
  EXPECT_DOUBLE_EQ(rig.registry.find(2)->position.x(), 12);
}

TEST(FleetRegistry, WithoutAFleetEveryAgentIsWelcome) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  EventLog log;
  Verifier verifier(roster());
  FleetRegistry registry(bus, ex, log, verifier);
  const Signer signer(3, simulation_key(3));
  Publisher<aerie_msgs::heartbeat_t> pub(bus, ex, std::string(channels::kHeartbeat), 3, &signer);
  aerie_msgs::heartbeat_t hb{};
  hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
  pub.publish(hb);
  ex.run_for(10ms);
  ASSERT_FALSE(log.events().empty());
  EXPECT_EQ(log.events().front().text, "agent 3 appeared");
  EXPECT_EQ(log.events().front().level, EventLevel::kInfo);
  EXPECT_EQ(registry.link(3), LinkState::kUp);
}

}  // namespace
}  // namespace aerie
