// Shared by the mission-side tests (mission_manager, mission_distribution, reliable_commands,
// operator_gateway, replanner, fleet_view, ground_station): the real InProcessBus on a
// LockstepExecutor with real signing, three small test agents (TestAgent: they verify and
// acknowledge missions and commands and report status, heartbeat and odometry; not the real
// on-board agent), the ground station's mission manager and fleet view (Rig), and a test
// operator that can also send what `aerie command` never would (TestOperator).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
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
#include "protocol/codec.hpp"
#include "protocol/config.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie::mission_test {

using namespace std::chrono_literals;
using aerie_msgs::command_kind_t;
using aerie_msgs::mission_state_t;

inline const std::string kArena =
    std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.geojson";
inline const std::string kFleet = std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml";
inline constexpr std::int32_t kGs = aerie_msgs::header_t::GROUND_STATION;

// The roster of every test: the ground station, the operator, the simulator and agents 1..3, each
// with its simulation key.
inline const Roster& roster() {
  static const Roster r = simulation_roster({1, 2, 3});
  return r;
}

// A stand-in for the on-board agent: verifies and acknowledges missions and commands (each
// command id once), and reports a status at 1 Hz, a heartbeat at 1 Hz and odometry at 5 Hz, until
// it is made silent. Tests set what it reports.
struct TestAgent {
  TestAgent(Bus& bus, LockstepExecutor& ex, int agent_id)
      : id(agent_id),
        ex(ex),
        signer(id, simulation_key(id)),
        verifier(roster()),
        ack_pub(bus, ex, std::string(channels::kAck), id, &signer),
        status_pub(bus, ex, std::string(channels::kAgentStatus), id, &signer),
        odom_pub(bus, ex, std::string(channels::kOdometry), id, &signer),
        hb_pub(bus, ex, std::string(channels::kHeartbeat), id, &signer) {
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
    if (position_override) o.position = *position_override;
    o.orientation[0] = 1;
    odom_pub.publish(o);
  }

  int id;
  std::optional<aerie_msgs::vec3_t> position_override;  // odometry reports this position if set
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
        gs_signer(kGs, simulation_key(kGs)),
        gs_verifier(roster()),
        manager(bus, ex, gs_signer, gs_verifier, coverage::load_arena_geojson(kArena),
                load_fleet(kFleet), log, options(replan, auto_start)),
        view(bus, ex, log, gs_verifier, &manager) {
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

// The operator's side of `aerie command`, in lockstep: signed requests on the operator channel,
// the ground station's signed replies collected. It sends as `sender` with the key of node
// `key_id` (another node's key: a forgery).
struct TestOperator {
  TestOperator(Bus& bus, LockstepExecutor& ex, std::int32_t key_id = kOperator,
               std::int32_t sender = kOperator)
      : bus(bus),
        ex(ex),
        signer(sender, simulation_key(key_id)),
        verifier(roster()),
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

}  // namespace aerie::mission_test
