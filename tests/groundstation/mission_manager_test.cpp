// Mission distribution, commands, lost-agent re-planning and the fleet view, on the lockstep
// executor with the real InProcessBus and real signing. The agents here are small test clients
// (TestAgent below) that acknowledge missions and commands and report status; the real on-board
// agent is a later issue.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "coverage/arena.hpp"
#include "coverage/coverage_check.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/mission_manager.hpp"
#include "protocol/channels.hpp"
#include "protocol/config.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::command_kind_t;
using aerie_msgs::mission_state_t;

const std::string kArena = std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.geojson";
const std::string kFleet = std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml";
constexpr std::int32_t kGs = aerie_msgs::header_t::GROUND_STATION;

std::vector<SigningKey> keys() {
  static const std::vector<SigningKey> k = {generate_key(kGs), generate_key(1), generate_key(2),
                                            generate_key(3),
                                            generate_key(aerie_msgs::header_t::OPERATOR)};
  return k;
}
SigningKey key(std::int32_t id) {
  for (const SigningKey& k : keys())
    if (k.id == id) return k;
  throw std::logic_error("no key");
}

// A stand-in for the on-board agent: verifies and acknowledges missions and commands (each
// command id once), and reports a status at 1 Hz, a heartbeat at 1 Hz and odometry at 5 Hz, until
// it is made silent. Tests set what it reports.
struct TestAgent {
  TestAgent(Bus& bus, LockstepExecutor& ex, int agent_id)
      : id(agent_id),
        ex(ex),
        signer(key(id)),
        verifier(keys()),
        ack_pub(bus, ex, std::string(channels::kAck), id, &signer),
        status_pub(bus, ex, std::string(channels::kAgentStatus), id),
        odom_pub(bus, ex, std::string(channels::kOdometry), id),
        hb_pub(bus, ex, std::string(channels::kHeartbeat), id) {
    mission_sub = subscribe_signed<aerie_msgs::mission_t>(
        bus, channels::mission(id), verifier, ex, [this](const aerie_msgs::mission_t& m, auto) {
          ++missions_received;
          if (silent) return;
          if (m.mission_id != mission.mission_id) {
            mission = m;
            waypoint_index = m.start_index;
          }
          if (ack_missions) ack(aerie_msgs::ack_t::SUBJECT_MISSION, m.mission_id);
        });
    command_sub = subscribe_signed<aerie_msgs::command_t>(
        bus, std::string(channels::kCommand), verifier, ex,
        [this](const aerie_msgs::command_t& c, auto) {
          if (silent) return;
          if (c.target != id && c.target != aerie_msgs::command_t::FLEET) return;
          if (commands.insert(c.command_id).second) kinds.push_back(c.kind.value);
          ack(aerie_msgs::ack_t::SUBJECT_COMMAND, c.command_id);
        });
    status_timer = ex.every(
        1s, [this] { report(); }, 10ms * id);
    odom_timer = ex.every(
        200ms, [this] { odometry(); }, 20ms * id);
  }

  void ack(std::int8_t subject, std::int64_t ref) {
    aerie_msgs::ack_t a{};
    a.agent_id = id;
    a.subject = subject;
    a.ref_id = ref;
    a.accepted = true;
    ack_pub.publish(a);
  }
  void report() {
    if (silent) return;
    aerie_msgs::agent_status_t s{};
    s.agent_id = id;
    s.mission_state.value = state;
    s.mission_id = mission.mission_id;
    s.battery_voltage = 16.2;
    s.battery_remaining = 0.8;
    s.rtk_fix.value = aerie_msgs::rtk_fix_t::FIXED;
    s.rtk_correction_age = 0.4;
    s.estimator_health.value = estimator;
    s.waypoint_index = waypoint_index;
    s.waypoint_count = mission.num_waypoints;
    status_pub.publish(s);
    aerie_msgs::heartbeat_t hb{};
    hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
    hb_pub.publish(hb);
  }
  void odometry() {
    if (silent || mission.waypoints.empty()) return;
    aerie_msgs::odometry_t o{};
    o.agent_id = id;
    const auto i = static_cast<std::size_t>(std::max(0, waypoint_index - 1));
    o.position = mission.waypoints[std::min(i, mission.waypoints.size() - 1)].position;
    o.orientation[0] = 1;
    odom_pub.publish(o);
  }

  int id;
  LockstepExecutor& ex;
  Signer signer;
  Verifier verifier;
  Publisher<aerie_msgs::ack_t> ack_pub;
  Publisher<aerie_msgs::agent_status_t> status_pub;
  Publisher<aerie_msgs::odometry_t> odom_pub;
  Publisher<aerie_msgs::heartbeat_t> hb_pub;
  Subscription mission_sub, command_sub;
  TimerHandle status_timer, odom_timer;

  bool silent = false;
  bool ack_missions = true;
  std::int8_t state = mission_state_t::IDLE;
  std::int8_t estimator = aerie_msgs::estimator_health_t::OK;
  int waypoint_index = 0;
  aerie_msgs::mission_t mission{};
  int missions_received = 0;
  std::set<std::int64_t> commands;
  std::vector<std::int8_t> kinds;
};

// The ground station (mission manager and fleet view) and three test agents on one lockstep
// executor and one InProcessBus.
struct Rig {
  explicit Rig(bool replan = true, bool auto_start = false)
      : ex(from_utime(1'760'000'000'000'000)),
        bus(ex),
        gs_signer(key(kGs)),
        gs_verifier(keys()),
        manager(bus, ex, gs_signer, gs_verifier, coverage::load_arena_geojson(kArena),
                load_fleet(kFleet), log, options(replan, auto_start)),
        view(bus, ex, log, &manager) {
    for (int id = 1; id <= 3; ++id) agents.emplace(id, std::make_unique<TestAgent>(bus, ex, id));
  }
  static MissionManagerOptions options(bool replan, bool auto_start) {
    MissionManagerOptions o;
    o.replan = replan;
    o.auto_start = auto_start;
    return o;
  }
  TestAgent& agent(int id) { return *agents.at(id); }
  bool logged(const std::string& part) const {
    return std::any_of(log.events().begin(), log.events().end(),
                       [&](const Event& e) { return e.text.find(part) != std::string::npos; });
  }

  LockstepExecutor ex;
  InProcessBus bus;
  EventLog log;
  Signer gs_signer;
  Verifier gs_verifier;
  MissionManager manager;
  FleetView view;
  std::map<int, std::unique_ptr<TestAgent>> agents;
};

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

TEST(MissionManager, MissionsAreResentUntilAckedThenStop) {
  Rig rig;
  rig.agent(2).ack_missions = false;
  rig.manager.start();
  rig.ex.run_for(4500ms);
  EXPECT_EQ(rig.agent(1).missions_received, 1);
  EXPECT_EQ(rig.agent(3).missions_received, 1);
  EXPECT_EQ(rig.agent(2).missions_received, 5);  // t = 0, 1, 2, 3, 4 s
  EXPECT_FALSE(rig.manager.agents().at(2).mission_acked);
  rig.agent(2).ack_missions = true;
  rig.ex.run_for(1s);  // the send at 5 s is acked
  EXPECT_TRUE(rig.manager.agents().at(2).mission_acked);
  const int received = rig.agent(2).missions_received;
  rig.ex.run_for(10s);
  EXPECT_EQ(rig.agent(2).missions_received, received);
  EXPECT_TRUE(rig.logged("acknowledged by agent 2 after 6 send(s)"));
  // The mission carries the arena, the agent's regions, launch, altitude and its path.
  const aerie_msgs::mission_t& m = rig.agent(1).mission;
  const auto& plan = *rig.manager.agents().at(1).plan;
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
  Signer s1(key(1));
  aerie_msgs::ack_t t = a;
  t.header.utime = to_utime(rig.ex.now());
  t.header.sender = 1;
  t.header.seq = 100;
  t.ref_id = mission - 1;
  s1.sign(t);
  t.ref_id = mission;
  ASSERT_TRUE(rig.bus.publish(channels::kAck, encode(t)));
  // Signed with agent 2's key but claiming to be agent 1.
  Signer s2(key(2));
  Publisher<aerie_msgs::ack_t> impostor(rig.bus, rig.ex, std::string(channels::kAck), 2, &s2);
  impostor.publish(a);
  rig.ex.run_for(3s);
  EXPECT_FALSE(rig.manager.agents().at(1).mission_acked);
  EXPECT_GE(rig.agent(1).missions_received, 4);  // still resent
  EXPECT_TRUE(rig.logged("refused ack: ack_t from 1 on AERIE_ACK: unsigned"));
  EXPECT_TRUE(rig.logged("refused ack: ack_t from 1 on AERIE_ACK: signature does not match"));
  EXPECT_TRUE(rig.logged("refused ack: sender 2 acknowledges for agent 1"));
  EXPECT_EQ(rig.manager.refused_messages(), 3u);
}

TEST(MissionManager, UnsignedOrTamperedCommandIsIgnoredAndLogged) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(2s);
  aerie_msgs::command_t c{};
  c.target = aerie_msgs::command_t::FLEET;
  c.command_id = 42;
  c.kind.value = command_kind_t::ABORT;
  Publisher<aerie_msgs::command_t> forger(rig.bus, rig.ex, std::string(channels::kCommand),
                                          aerie_msgs::header_t::OPERATOR);
  forger.publish(c);  // unsigned
  Signer op(key(kGs));
  aerie_msgs::command_t t = c;
  t.header.utime = to_utime(rig.ex.now());
  t.header.sender = kGs;
  t.header.seq = 1000;
  op.sign(t);
  t.kind.value = command_kind_t::LAND;  // tampered after signing
  ASSERT_TRUE(rig.bus.publish(channels::kCommand, encode(t)));
  rig.ex.run_for(2s);
  for (int id = 1; id <= 3; ++id) EXPECT_TRUE(rig.agent(id).commands.empty()) << id;
  EXPECT_TRUE(
      rig.logged("refused command on the bus: command_t from 1002 on AERIE_COMMAND: "
                 "unsigned"));
  EXPECT_TRUE(
      rig.logged("refused command on the bus: command_t from 1000 on AERIE_COMMAND: "
                 "signature does not match"));
  rig.view.rebuild();
  EXPECT_EQ(rig.view.snapshot()->totals.refused_messages, 2u);
}

TEST(MissionManager, CommandToFleetReachesAllAndIsAcked) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  rig.agent(3).silent = true;  // does not ack at first: the command is resent to it
  const std::int64_t id = rig.manager.command(aerie_msgs::command_t::FLEET, command_kind_t::PAUSE);
  ASSERT_NE(id, 0);
  rig.ex.run_for(1200ms);
  ASSERT_EQ(rig.manager.pending_commands().count(id), 1u);
  EXPECT_EQ(rig.manager.pending_commands().at(id).waiting, std::set<int>{3});
  rig.agent(3).silent = false;
  rig.ex.run_for(1s);
  EXPECT_TRUE(rig.manager.pending_commands().empty());
  for (int a = 1; a <= 3; ++a) {
    EXPECT_EQ(rig.agent(a).kinds, std::vector<std::int8_t>{command_kind_t::PAUSE}) << a;
  }
  EXPECT_TRUE(rig.logged("PAUSE to FLEET"));
  EXPECT_TRUE(rig.logged("(PAUSE) acknowledged by agent 3"));
  // One agent only.
  const std::int64_t rtl = rig.manager.command(2, command_kind_t::RETURN_TO_LAUNCH);
  rig.ex.run_for(500ms);
  EXPECT_GT(rtl, id);
  EXPECT_EQ(rig.agent(2).kinds.back(), command_kind_t::RETURN_TO_LAUNCH);
  EXPECT_EQ(rig.agent(1).kinds.size(), 1u);
  EXPECT_TRUE(rig.manager.pending_commands().empty());
}

// The operator's side of `aerie command`, in lockstep: signed requests on the operator channel,
// the ground station's signed replies collected.
struct TestOperator {
  TestOperator(Bus& bus, LockstepExecutor& ex, std::int32_t key_id = kOperator,
               std::int32_t sender = kOperator)
      : bus(bus),
        ex(ex),
        signer(key(key_id)),
        verifier(keys()),
        pub(bus, ex, std::string(channels::kOperatorCommand), sender, &signer) {
    sub = subscribe_signed<aerie_msgs::operator_reply_t>(
        bus, std::string(channels::kOperatorReply), verifier, ex,
        [this](const aerie_msgs::operator_reply_t& r, auto) { replies.push_back(r); });
  }
  static constexpr std::int32_t kOperator = aerie_msgs::header_t::OPERATOR;
  aerie_msgs::command_t request(std::int64_t id, std::int32_t target, std::int8_t kind) {
    aerie_msgs::command_t c{};
    c.command_id = id;
    c.target = target;
    c.kind.value = kind;
    pub.publish(c);
    return c;
  }
  const aerie_msgs::operator_reply_t* reply_to(std::int64_t id) const {
    for (const auto& r : replies)
      if (r.request_id == id) return &r;
    return nullptr;
  }
  Bus& bus;
  LockstepExecutor& ex;
  Signer signer;
  Verifier verifier;
  Publisher<aerie_msgs::command_t> pub;
  Subscription sub;
  std::vector<aerie_msgs::operator_reply_t> replies;
};

TEST(OperatorCommand, SignedRequestIsExecutedAckedByAgentsAndAnswered) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  TestOperator op(rig.bus, rig.ex);
  rig.agent(3).silent = true;  // acks late: the ground station re-sends to it
  op.request(7001, aerie_msgs::command_t::FLEET, command_kind_t::PAUSE);
  rig.ex.run_for(100ms);
  const auto* r = op.reply_to(7001);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->accepted) << r->reason;
  EXPECT_EQ(r->operator_id, TestOperator::kOperator);
  EXPECT_EQ(r->header.sender, kGs);
  ASSERT_EQ(rig.manager.pending_commands().count(r->command_id), 1u);
  EXPECT_EQ(rig.manager.pending_commands().at(r->command_id).waiting, std::set<int>{3});
  EXPECT_NE(r->reason.find("PAUSE to FLEET"), std::string::npos) << r->reason;
  const std::int64_t command_id = r->command_id;
  rig.agent(3).silent = false;
  rig.ex.run_for(1s);
  EXPECT_TRUE(rig.manager.pending_commands().empty());
  for (int a = 1; a <= 3; ++a) {
    EXPECT_EQ(rig.agent(a).kinds, std::vector<std::int8_t>{command_kind_t::PAUSE}) << a;
    EXPECT_EQ(rig.agent(a).commands, std::set<std::int64_t>{command_id}) << a;
  }
  EXPECT_TRUE(rig.logged("operator request 7001 accepted: command"));

  // The same request re-sent (freshly signed, as `aerie command` re-sends until answered): the
  // first answer again, nothing executed twice.
  op.request(7001, aerie_msgs::command_t::FLEET, command_kind_t::PAUSE);
  rig.ex.run_for(1s);
  ASSERT_EQ(op.replies.size(), 2u);
  EXPECT_EQ(op.replies[1].command_id, command_id);
  EXPECT_TRUE(op.replies[1].accepted);
  for (int a = 1; a <= 3; ++a) EXPECT_EQ(rig.agent(a).kinds.size(), 1u) << a;
  EXPECT_EQ(rig.manager.operator_requests(), 1u);

  // One MAV only, every kind.
  const std::int8_t kinds[] = {command_kind_t::START,  command_kind_t::PAUSE,
                               command_kind_t::RESUME, command_kind_t::ABORT,
                               command_kind_t::LAND,   command_kind_t::RETURN_TO_LAUNCH};
  std::int64_t rid = 8000;
  for (std::int8_t k : kinds) {
    op.request(++rid, 2, k);
    rig.ex.run_for(500ms);
    ASSERT_NE(op.reply_to(rid), nullptr);
    EXPECT_TRUE(op.reply_to(rid)->accepted);
    EXPECT_EQ(rig.agent(2).kinds.back(), k);
  }
  EXPECT_EQ(rig.agent(1).kinds.size(), 1u);
  EXPECT_EQ(rig.agent(2).kinds.size(), 7u);
  EXPECT_EQ(rig.manager.refused_messages(), 0u);
}

TEST(OperatorCommand, UnsignedReplayedForgedAndBadRequestsAreRefusedLoggedAndAnswered) {
  Rig rig;
  rig.manager.start();
  rig.ex.run_for(1500ms);
  TestOperator op(rig.bus, rig.ex);

  // Unsigned.
  aerie_msgs::command_t c{};
  c.command_id = 1;
  c.target = aerie_msgs::command_t::FLEET;
  c.kind.value = command_kind_t::ABORT;
  Publisher<aerie_msgs::command_t> unsigned_pub(
      rig.bus, rig.ex, std::string(channels::kOperatorCommand), TestOperator::kOperator);
  unsigned_pub.publish(c);
  rig.ex.run_for(100ms);
  ASSERT_NE(op.reply_to(1), nullptr);
  EXPECT_FALSE(op.reply_to(1)->accepted);
  EXPECT_NE(op.reply_to(1)->reason.find("unsigned"), std::string::npos);
  EXPECT_TRUE(
      rig.logged("refused operator command: command_t from 1002 on "
                 "AERIE_OPERATOR_COMMAND: unsigned"));

  // Replayed: a valid request's bytes sent again are refused (the first one was executed).
  const aerie_msgs::command_t sent = op.request(2, 1, command_kind_t::LAND);
  rig.ex.run_for(100ms);
  ASSERT_NE(op.reply_to(2), nullptr);
  EXPECT_TRUE(op.reply_to(2)->accepted);
  ASSERT_TRUE(rig.bus.publish(channels::kOperatorCommand, encode(sent)));
  rig.ex.run_for(100ms);
  ASSERT_EQ(op.replies.size(), 3u);
  EXPECT_FALSE(op.replies.back().accepted);
  EXPECT_NE(op.replies.back().reason.find("replay"), std::string::npos) << op.replies.back().reason;
  EXPECT_EQ(rig.agent(1).kinds, std::vector<std::int8_t>{command_kind_t::LAND});

  // Tampered after signing.
  aerie_msgs::command_t t = sent;
  t.header.seq += 10;
  t.header.utime = to_utime(rig.ex.now());
  op.signer.sign(t);
  t.kind.value = command_kind_t::START;
  ASSERT_TRUE(rig.bus.publish(channels::kOperatorCommand, encode(t)));
  rig.ex.run_for(100ms);
  EXPECT_TRUE(rig.logged("signature does not match"));

  // An agent's key cannot speak for the operator; an agent cannot send operator requests.
  TestOperator agent_key(rig.bus, rig.ex, /*key_id=*/1);
  agent_key.request(3, aerie_msgs::command_t::FLEET, command_kind_t::ABORT);
  TestOperator agent_sender(rig.bus, rig.ex, /*key_id=*/1, /*sender=*/1);
  agent_sender.request(4, aerie_msgs::command_t::FLEET, command_kind_t::ABORT);
  // No such agent; not a command kind.
  op.request(5, 9, command_kind_t::LAND);
  op.request(6, 2, 42);
  rig.ex.run_for(2s);
  EXPECT_TRUE(rig.logged("request 3 signed with key 1, not the operator's key 1002"));
  EXPECT_TRUE(rig.logged("request 4 from sender 1: only the operator (1002) sends these"));
  EXPECT_TRUE(rig.logged("request 5: LAND to agent 9: no such agent in the fleet"));
  EXPECT_TRUE(rig.logged("request 6: UNKNOWN(42) is not a command"));
  for (std::int64_t id : {5, 6}) {
    ASSERT_NE(op.reply_to(id), nullptr) << id;
    EXPECT_FALSE(op.reply_to(id)->accepted) << id;
    EXPECT_EQ(op.reply_to(id)->command_id, 0) << id;
  }
  for (int a = 2; a <= 3; ++a) EXPECT_TRUE(rig.agent(a).kinds.empty()) << a;
  EXPECT_EQ(rig.agent(1).kinds.size(), 1u);
  EXPECT_EQ(rig.manager.refused_messages(), 7u);
  // Agents never act on the operator channel: only the ground station's commands reach them.
  rig.view.rebuild();
  EXPECT_EQ(rig.view.snapshot()->totals.refused_messages, 7u);
}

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
  EXPECT_EQ(rig.manager.agents().at(2).link, MissionManager::Link::kUp);
  rig.ex.run_until(silent_at + 3000ms);
  EXPECT_EQ(rig.manager.agents().at(2).link, MissionManager::Link::kLost);
  EXPECT_EQ(rig.manager.replans(), 1);
  rig.ex.run_for(500ms);
  EXPECT_GT(rig.agent(1).mission.mission_id, old1);
  EXPECT_TRUE(rig.manager.agents().at(1).mission_acked);
  EXPECT_TRUE(rig.manager.agents().at(3).mission_acked);
  EXPECT_TRUE(rig.logged("agent 2 lost"));
  EXPECT_TRUE(rig.logged("re-planned after losing agent 2"));

  // Flown (estimated from the reported waypoint indices) plus the new missions, as the agents
  // received them, cover the free area.
  std::vector<coverage::Swath> all = rig.manager.flown_swaths();
  for (int id : {1, 3}) {
    const aerie_msgs::mission_t& m = rig.agent(id).mission;
    const coverage::AgentPlan& p = *rig.manager.agents().at(id).plan;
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
  EXPECT_EQ(snap->mav(2)->link, "LOST");
  EXPECT_EQ(snap->totals.lost, 1);
  EXPECT_EQ(snap->totals.replans, 1);
}

TEST(MissionManager, ReplanningOffSendsNoNewMissions) {
  Rig rig(/*replan=*/false);
  fly_and_lose_agent_2(rig);
  const int before1 = rig.agent(1).missions_received;
  const int before3 = rig.agent(3).missions_received;
  rig.ex.run_for(10s);
  EXPECT_EQ(rig.manager.agents().at(2).link, MissionManager::Link::kLost);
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
  EXPECT_EQ(rig.manager.agents().at(1).link, MissionManager::Link::kLost);
  EXPECT_EQ(rig.manager.replans(), 0);
  EXPECT_TRUE(rig.logged("agent 1 was not exploring: no re-plan"));
}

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
  EXPECT_EQ(snap->mav(1)->link, "UP");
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
  FleetView view(bus, ex, log, nullptr, nullptr, [&] { return health; });
  TestAgent a(bus, ex, 3);
  a.state = mission_state_t::TAKEOFF;
  ex.run_for(1500ms);
  auto snap = view.snapshot();
  ASSERT_TRUE(snap->rtk.has_value());
  EXPECT_EQ(snap->rtk->lcm.frames, 42u);
  ASSERT_NE(snap->mav(3), nullptr);
  EXPECT_EQ(snap->mav(3)->link, "UP");
  EXPECT_EQ(snap->mav(3)->mission_state, "TAKEOFF");
  const std::vector<std::uint8_t> garbage = {1, 2, 3};
  bus.publish(channels::kAgentStatus, garbage);
  a.silent = true;
  ex.run_for(4s);
  EXPECT_EQ(view.snapshot()->totals.refused_messages, 1u);
  EXPECT_EQ(view.snapshot()->events.back().text,
            "1 undecodable status/odometry/heartbeat message(s) refused");
  EXPECT_EQ(view.snapshot()->mav(3)->link, "LOST");
  EXPECT_GT(*view.snapshot()->mav(3)->link_age_s, 3.0);
}

std::string fleet_error(const std::string& text) {
  try {
    parse_fleet(text, "fleet.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FleetConfig, DuplicateIdsAreRefused) {
  const std::string e = fleet_error(
      "agents:\n"
      "  - id: 1\n"
      "  - id: 2\n"
      "  - id: 2\n");
  EXPECT_NE(e.find("fleet.yaml:4:9"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate agent id 2 (also agents[1])"), std::string::npos) << e;
}

TEST(FleetConfig, UnknownKeysAndBadValuesAreRefused) {
  EXPECT_NE(fleet_error("agents:\n  - id: 1\n    altitud: 5\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(fleet_error("camera: {fov_deg: 190}\nagents:\n  - id: 1\n").find("(0, 180)"),
            std::string::npos);
  EXPECT_NE(fleet_error("agents: []\n").find("at least one agent"), std::string::npos);
  EXPECT_NE(fleet_error("agents:\n  - id: 1\n    launch: {east: 1, latitude: 2}\n")
                .find("either east and north"),
            std::string::npos);
}

TEST(FleetConfig, LaunchPointsInEnuOrWgs84OrFromTheArena) {
  const coverage::Arena arena = coverage::load_arena_geojson(kArena);
  const FleetConfig f = parse_fleet(
      "camera: {fov_deg: 80, aspect: 0.75}\n"
      "speed_mps: 3\n"
      "agents:\n"
      "  - id: 1\n"
      "  - id: 7\n"
      "    altitude_m: 9\n"
      "    launch: {east: 10, north: -5}\n"
      "  - id: 8\n"
      "    launch: {latitude: 24.4672, longitude: 54.6031}\n",
      "fleet.yaml");
  const auto specs = agent_specs(f, arena);
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[0].launch, arena.launches.at(1));
  EXPECT_DOUBLE_EQ(specs[0].altitude_m, 5);
  EXPECT_EQ(specs[1].launch, coverage::Point(10, -5));
  EXPECT_DOUBLE_EQ(specs[1].altitude_m, 9);
  EXPECT_NEAR(specs[2].launch.norm(), 0, 1e-3);  // the arena's origin (bbox centre) to 7 digits
  EXPECT_DOUBLE_EQ(specs[2].altitude_m, 7);
  EXPECT_DOUBLE_EQ(f.params.fov_deg, 80);
  EXPECT_DOUBLE_EQ(f.params.kinematics.speed, 3);
  // The deployed example loads.
  EXPECT_EQ(load_fleet(kFleet).agents.size(), 3u);
}

}  // namespace
}  // namespace aerie
