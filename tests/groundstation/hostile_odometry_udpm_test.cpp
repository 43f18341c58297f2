// A real aerie-gs (wall clock) on real LCM udpm (a private network namespace, see udpm_main.cpp)
// fed hostile odometry while it flies a fleet of three hand-made agents: agent 2 reports NaN
// positions, agent 3 first 1e12 m and then a finite position 5 km away, agent 42 (not in the
// fleet) heartbeats; then agent 1 falls silent while exploring. The ground station must re-plan
// agent 1's remainder to agents 2 and 3 without crashing, refuse the invalid odometry at
// reception (logged), refuse the absurd start (logged), send no waypoint outside the arena, and
// track no MAV 42.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One hand-made agent: heartbeat, status (EXPLORE) and odometry at 5 Hz while `talking`, signed
// with the agent's own key (a compromised agent: what it says about itself is authentic).
struct FakeAgent {
  FakeAgent(Bus& bus, Executor& ex, int id)
      : id(id),
        signer(id, simulation_key(id)),
        hb(bus, ex, std::string(channels::kHeartbeat), id, &signer),
        status(bus, ex, std::string(channels::kAgentStatus), id, &signer),
        odom(bus, ex, std::string(channels::kOdometry), id, &signer) {}
  void tick() {
    if (!talking) return;
    aerie_msgs::heartbeat_t h{};
    h.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
    hb.publish(h);
    aerie_msgs::agent_status_t s{};
    s.agent_id = id;
    s.mission_state.value = aerie_msgs::mission_state_t::EXPLORE;
    s.mission_id = mission_id;
    s.battery_voltage = 16;
    s.battery_remaining = 0.9;
    s.rtk_correction_age = 0.5;
    s.waypoint_count = waypoints;
    s.waypoint_index = waypoints > 2 ? 2 : 0;
    status.publish(s);
    aerie_msgs::odometry_t o{};
    o.agent_id = id;
    o.position = {x, y, 5};
    o.orientation[0] = 1;
    odom.publish(o);
  }
  int id;
  Signer signer;
  bool talking = true;
  double x = 0, y = 0;
  std::int64_t mission_id = 0;
  std::int32_t waypoints = 0;
  Publisher<aerie_msgs::heartbeat_t> hb;
  Publisher<aerie_msgs::agent_status_t> status;
  Publisher<aerie_msgs::odometry_t> odom;
};

TEST(HostileOdometry, GroundStationReplansWithoutCrashOrAbsurdWaypoints) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const fs::path dir =
      fs::temp_directory_path() / ("aerie_hostile_odometry_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The fleet file with the simulation keys' roster, and the ground station's private key.
  const fs::path key = dir / "gs.key";
  simulation_key(aerie_msgs::header_t::GROUND_STATION).save(key);
  const fs::path fleet = dir / "fleet.yaml";
  {
    std::ifstream in(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
    std::ofstream out(fleet);
    out << in.rdbuf() << "\n" << simulation_roster({1, 2, 3}).yaml();
  }
  const std::string url = test::udpm_url(7664);
  const fs::path gs_log = dir / "gs.log";
  ChildProcess gs({"/bin/sh", "-c",
                   "exec " + std::string(AERIE_BIN_DIR) + "/aerie-gs --bus '" + url + "' --key " +
                       key.string() + " --arena " + AERIE_SOURCE_DIR +
                       "/deploy/arenas/mbzirc_ch3.yaml --fleet " + fleet.string() +
                       " --http off --duration 60 >" + gs_log.string() + " 2>&1"});

  RealtimeExecutor ex;
  LcmBus bus(url);
  bus.attach(ex);
  // Every mission the ground station sends, decoded without any check (an absurd one would show).
  std::map<int, std::vector<aerie_msgs::mission_t>> missions;
  auto mission_sub =
      bus.subscribe(std::string(channels::kMissionPrefix) + ".*", [&](const BusMessage& m) {
        if (auto msg = decode<aerie_msgs::mission_t>(m.data)) {
          auto& got = missions[msg->agent_id];
          if (got.empty() || got.back().mission_id != msg->mission_id) got.push_back(*msg);
        }
      });
  std::vector<std::unique_ptr<FakeAgent>> agents;
  for (int id : {1, 2, 3, 42}) agents.push_back(std::make_unique<FakeAgent>(bus, ex, id));
  FakeAgent& a1 = *agents[0];
  FakeAgent& a2 = *agents[1];
  FakeAgent& a3 = *agents[2];
  a1.x = -30;
  a2.x = std::numeric_limits<double>::quiet_NaN();
  a3.x = 1e12;
  auto ticker = ex.every(200ms, [&] {
    for (auto& a : agents) a->tick();
  });
  const auto run_until = [&](auto done, std::chrono::seconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done() && std::chrono::steady_clock::now() < deadline) ex.run_for(50ms);
    return done();
  };

  // The first missions, one per fleet MAV.
  ASSERT_TRUE(run_until([&] { return missions.size() >= 3; }, 30s)) << slurp(gs_log);
  for (auto& a : agents) {
    if (missions.count(a->id) == 0) continue;
    a->mission_id = missions[a->id].front().mission_id;
    a->waypoints = missions[a->id].front().num_waypoints;
  }
  ex.run_for(2s);
  a3.x = 5000;  // finite, passes reception, but far outside the arena
  ex.run_for(1s);
  a1.talking = false;  // lost while exploring: re-plan among 2 and 3
  ASSERT_TRUE(run_until([&] { return missions[2].size() >= 2 && missions[3].size() >= 2; }, 30s))
      << slurp(gs_log);
  ex.run_for(1s);
  EXPECT_TRUE(gs.running()) << slurp(gs_log);

  for (int id : {2, 3}) {
    const aerie_msgs::mission_t& m = missions[id].back();
    ASSERT_GT(m.num_waypoints, 0) << id;
    for (const auto& w : m.waypoints) {
      EXPECT_TRUE(std::isfinite(w.position.x) && std::isfinite(w.position.y)) << id;
      EXPECT_LE(std::abs(w.position.x), 45.0 + 1e-6) << id;  // the arena is 90 m x 60 m
      EXPECT_LE(std::abs(w.position.y), 30.0 + 1e-6) << id;
    }
  }
  EXPECT_EQ(missions.count(42), 0u);

  gs.signal(SIGINT);
  const auto st = gs.wait_for(10000ms);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->shell_code(), 0) << slurp(gs_log);
  const std::string log = slurp(gs_log);
  EXPECT_NE(log.find("re-planned after losing agent 1"), std::string::npos) << log;
  EXPECT_NE(log.find("dropped an invalid odometry_t on AERIE_ODOMETRY: position.x = nan"),
            std::string::npos)
      << log;
  // The flood of invalid odometry is one warning a second, counting the ones in between.
  EXPECT_NE(log.find("more dropped on this subscription since the last warning"), std::string::npos)
      << log;
  EXPECT_NE(log.find("agent 3's odometry is not used as its re-plan start: (5000.0, 0.0) m lies "
                     "more than 50 m outside the arena"),
            std::string::npos)
      << log;
  // Agent 42 signs with a key the fleet file does not list: refused before the fleet registry.
  EXPECT_NE(log.find("from 42 on AERIE_HEARTBEAT: sender is not in the fleet file's nodes"),
            std::string::npos)
      << log;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aerie
