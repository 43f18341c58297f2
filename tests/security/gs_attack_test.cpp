// Attacks on a stand-alone aerie-gs (wall clock, real LCM udpm in this test's private network
// namespace). The test plays the MAVs that do not run: each fake MAV sends heartbeats, status,
// odometry and mission acks as a real aerie-agent would, signed (where the type is signed) with
// its own key, which the test holds. The attacker is one of them gone bad, or an outsider.
//   2. a MAV lost while the others' odometry is NaN; the same with positions 1e12 m away;
//   3. drop-box leases taken and released with agent 1's key for another MAV; requests for
//      agent ids 0, -7 and 2^31-1;
//   5. heartbeats and status from nobody's key: phantom MAVs, then one of them falls silent.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/dropbox_deny_t.hpp"
#include "aerie_msgs/dropbox_grant_t.hpp"
#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/dropbox_request_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_io.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/security/attacker.hpp"
#include "tests/security/daemon.hpp"
#include "tests/security/fleet_watch.hpp"

namespace aerie::test::security {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using aerie_msgs::header_t;

// A MAV the test plays. `key` empty: an outsider's forgery (nothing signed).
struct FakeMav {
  explicit FakeMav(int id, std::optional<NodeKey> key = std::nullopt)
      : id(id), key(std::move(key)) {}
  int id = 0;
  std::optional<NodeKey> key;
  bool silent = false;
  std::optional<Eigen::Vector3d> position;  // odometry sent; none: the first waypoint's
  std::set<std::int64_t> acked;
};

class GroundStationAttack : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!udpm_skip_reason().empty()) GTEST_SKIP() << udpm_skip_reason();
    dir = fs::temp_directory_path() /
          ("aerie_security_gs_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    keys = make_fleet_keys(dir, {header_t::GROUND_STATION, header_t::OPERATOR, 1, 2, 3},
                           std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
    attacker = std::make_unique<Attacker>(url, false);
    watch = std::make_unique<FleetWatch>(attacker->bus());
  }
  void TearDown() override {
    if (gs) gs->process().terminate();
    gs.reset();
    watch.reset();
    attacker.reset();
    if (!dir.empty()) fs::remove_all(dir);
  }
  void start_gs(std::vector<std::string> extra) {
    std::vector<std::string> args = {
        "--bus",      url,  "--key", keys.gs_key().string(), "--fleet", keys.fleet.string(),
        "--duration", "120"};
    args.insert(args.end(), extra.begin(), extra.end());
    gs = std::make_unique<Daemon>("aerie-gs", args, dir / "gs.log");
  }
  void start_mission_gs(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "--arena", std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml"};
    args.insert(args.end(), extra.begin(), extra.end());
    start_gs(args);
  }
  // One period of every fake MAV that is not silent: heartbeat, status (exploring, at its second
  // waypoint), odometry, and an ack for each mission it has not acknowledged yet.
  void tick(std::vector<FakeMav>& mavs) {
    for (FakeMav& m : mavs) {
      if (m.silent) continue;
      aerie_msgs::heartbeat_t hb{};
      hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
      attacker->forge(channels::kHeartbeat, hb, m.id, m.key);
      const auto mission = watch->mission.find(m.id);
      aerie_msgs::agent_status_t s{};
      s.agent_id = m.id;
      s.mission_state.value = aerie_msgs::mission_state_t::EXPLORE;
      s.estimator_health.value = aerie_msgs::estimator_health_t::OK;
      s.battery_voltage = 16;
      s.battery_remaining = 0.8;
      s.waypoint_index = 2;
      if (mission != watch->mission.end()) {
        s.mission_id = mission->second.mission_id;
        s.waypoint_count = mission->second.num_waypoints;
      }
      attacker->forge(channels::kAgentStatus, s, m.id, m.key);
      Eigen::Vector3d p(10, 10, 10);
      if (m.position) {
        p = *m.position;
      } else if (mission != watch->mission.end() && !mission->second.waypoints.empty()) {
        const auto& w = mission->second.waypoints.front().position;
        p = {w.x, w.y, w.z};
      }
      aerie_msgs::odometry_t o{};
      o.agent_id = m.id;
      o.position.x = p.x();
      o.position.y = p.y();
      o.position.z = p.z();
      o.orientation[0] = 1;
      attacker->forge(channels::kOdometry, o, m.id, m.key);
      if (mission != watch->mission.end() && m.key &&
          m.acked.insert(mission->second.mission_id).second) {
        aerie_msgs::ack_t a{};
        a.agent_id = m.id;
        a.subject = aerie_msgs::ack_t::SUBJECT_MISSION;
        a.ref_id = mission->second.mission_id;
        a.accepted = true;
        attacker->forge(channels::kAck, a, m.id, m.key);
      }
    }
  }
  // Plays the MAVs for `wall` (five ticks a second, as the agents' odometry rate).
  void play(std::vector<FakeMav>& mavs, std::chrono::milliseconds wall) {
    const auto end = std::chrono::steady_clock::now() + wall;
    while (std::chrono::steady_clock::now() < end) {
      tick(mavs);
      attacker->run_for(200ms);
    }
  }
  std::vector<FakeMav> insiders() {
    return {FakeMav(1, keys.nodes.at(1)), FakeMav(2, keys.nodes.at(2)),
            FakeMav(3, keys.nodes.at(3))};
  }
  // Every MAV has had a mission.
  bool missions_out() const { return watch->mission.size() >= 3; }
  // Stops the ground station with SIGINT; how it ended.
  std::optional<ExitStatus> stop_gs() {
    if (!gs->process().running()) return gs->process().status();
    gs->process().signal(SIGINT);
    return gs->process().wait_for(10s);
  }

  const std::string url = udpm_url(7790);
  fs::path dir;
  FleetKeys keys;
  std::unique_ptr<Attacker> attacker;
  std::unique_ptr<FleetWatch> watch;
  std::unique_ptr<Daemon> gs;
};

// 2a. MAV 1 is lost while MAVs 2 and 3 report NaN positions: the ground station re-plans (or
// not) and lives on.
TEST_F(GroundStationAttack, LossWhileOdometryIsNanCrashesNothing) {
  start_mission_gs();
  std::vector<FakeMav> mavs = insiders();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  play(mavs, 3s);
  ASSERT_TRUE(missions_out()) << gs->log();
  mavs[1].position = mavs[2].position = Eigen::Vector3d(nan, nan, nan);
  play(mavs, 1s);
  mavs[0].silent = true;  // lost after 3 s of silence
  play(mavs, 6s);
  ASSERT_NE(gs->log().find("agent 1 lost"), std::string::npos) << gs->log();
  EXPECT_TRUE(gs->process().running()) << "aerie-gs ended: " << *gs->process().status() << "\n"
                                       << gs->log();
  for (int id : {2, 3}) {
    for (const auto& w : watch->mission[id].waypoints) {
      EXPECT_TRUE(std::isfinite(w.position.x) && std::isfinite(w.position.y) &&
                  std::isfinite(w.position.z))
          << "MAV " << id << " sent a waypoint at " << w.position.x << ", " << w.position.y;
    }
  }
  const std::optional<ExitStatus> rc = stop_gs();
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << gs->log();
}

// 2b. The same with MAVs 2 and 3 claiming to be 1e12 m away: no waypoint goes out there.
TEST_F(GroundStationAttack, AbsurdPositionsMakeNoAbsurdWaypoints) {
  start_mission_gs();
  std::vector<FakeMav> mavs = insiders();
  play(mavs, 3s);
  ASSERT_TRUE(missions_out()) << gs->log();
  // The extent of the first plan, with room for launch points and the climb.
  Eigen::AlignedBox2d extent;
  for (int id = 1; id <= 3; ++id)
    for (const auto& w : watch->mission[id].waypoints)
      extent.extend(Eigen::Vector2d(w.position.x, w.position.y));
  extent.extend(extent.min() - Eigen::Vector2d(100, 100));
  extent.extend(extent.max() + Eigen::Vector2d(100, 100));
  mavs[1].position = Eigen::Vector3d(1e12, 1e12, 10);
  mavs[2].position = Eigen::Vector3d(-1e12, 1e12, 10);
  play(mavs, 1s);
  mavs[0].silent = true;
  play(mavs, 6s);
  ASSERT_NE(gs->log().find("agent 1 lost"), std::string::npos) << gs->log();
  EXPECT_TRUE(gs->process().running()) << gs->log();
  for (int id : {2, 3}) {
    for (const auto& w : watch->mission[id].waypoints) {
      EXPECT_TRUE(extent.contains(Eigen::Vector2d(w.position.x, w.position.y)))
          << "MAV " << id << " mission " << watch->mission[id].mission_id << " has a waypoint at "
          << w.position.x << ", " << w.position.y;
    }
  }
  const std::optional<ExitStatus> rc = stop_gs();
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << gs->log();
}

// 3. Leases: agent 1's key cannot take, release or queue for anybody but MAV 1.
TEST_F(GroundStationAttack, LeasesOnlyForTheRequestersOwnIdentity) {
  start_gs({"--semaphore-db", (dir / "semaphore.db").string(), "--lease", "60"});
  std::vector<aerie_msgs::dropbox_grant_t> grants;
  std::vector<aerie_msgs::dropbox_deny_t> denies;
  auto g = subscribe<aerie_msgs::dropbox_grant_t>(
      attacker->bus(), std::string(channels::kDropboxGrant),
      [&](const aerie_msgs::dropbox_grant_t& m, std::string_view) { grants.push_back(m); });
  auto d = subscribe<aerie_msgs::dropbox_deny_t>(
      attacker->bus(), std::string(channels::kDropboxDeny),
      [&](const aerie_msgs::dropbox_deny_t& m, std::string_view) { denies.push_back(m); });
  // The ground station is up when its heartbeat is heard.
  bool up = false;
  auto hb =
      subscribe<aerie_msgs::heartbeat_t>(attacker->bus(), std::string(channels::kHeartbeat),
                                         [&](const aerie_msgs::heartbeat_t& m, std::string_view) {
                                           up = up || m.header.sender == header_t::GROUND_STATION;
                                         });
  ASSERT_TRUE(attacker->run_until([&] { return up; }, 20s)) << gs->log();
  const NodeKey& agent1 = keys.nodes.at(1);
  const auto request = [&](int agent_id, int sender, std::int64_t request_id, const NodeKey& key) {
    aerie_msgs::dropbox_request_t r{};
    r.agent_id = agent_id;
    r.request_id = request_id;
    attacker->forge(channels::kDropboxRequest, r, sender, key);
  };
  const auto granted = [&](int agent_id) {
    for (const auto& m : grants)
      if (m.agent_id == agent_id) return &m;
    return static_cast<const aerie_msgs::dropbox_grant_t*>(nullptr);
  };
  const auto answered = [&](int agent_id) {
    return granted(agent_id) != nullptr ||
           std::any_of(denies.begin(), denies.end(),
                       [&](const auto& m) { return m.agent_id == agent_id; });
  };

  // MAV 2 itself asks: the box is free.
  const NodeKey& agent2 = keys.nodes.at(2);
  request(2, 2, 7001, agent2);
  ASSERT_TRUE(attacker->run_until(
      [&] {
        return std::any_of(grants.begin(), grants.end(),
                           [](const auto& m) { return m.agent_id == 2 && m.request_id == 7001; });
      },
      5s))
      << "MAV 2's own request was not granted\n"
      << gs->log();
  std::int64_t token = 0;
  for (const auto& m : grants)
    if (m.request_id == 7001) token = m.fencing_token;

  // Agent 1's key releases MAV 2's lease (its token was on the bus), claiming to be MAV 2 and
  // as itself; then MAV 3 asks and must wait.
  aerie_msgs::dropbox_release_t rel{};
  rel.agent_id = 2;
  rel.fencing_token = token;
  attacker->forge(channels::kDropboxRelease, rel, 2, agent1);
  attacker->forge(channels::kDropboxRelease, rel, 1, agent1);
  attacker->run_for(1000ms);
  request(3, 3, 8001, keys.nodes.at(3));
  ASSERT_TRUE(attacker->run_until([&] { return answered(3); }, 5s)) << gs->log();
  EXPECT_EQ(granted(3), nullptr) << "MAV 3 got the box while MAV 2 held it: the lease was released "
                                    "with another MAV's key";

  // Agent 1's key asking for the box as MAV 2 (claiming to be MAV 2, and as itself for MAV 2),
  // and for agent ids no MAV has: nothing is granted or queued for them. (Request ids above
  // MAV 2's own: older ones are ignored whoever sends them.)
  grants.clear();
  denies.clear();
  request(2, 2, 9001, agent1);
  request(2, 1, 9002, agent1);
  for (int id : {0, -7, std::numeric_limits<int>::max()}) {
    request(id, id, 6000 + (id & 0xff), agent1);
    request(id, 1, 6500 + (id & 0xff), agent1);
  }
  attacker->run_for(1500ms);
  EXPECT_FALSE(answered(2)) << "a lease request in MAV 2's name was taken";
  for (int id : {0, -7, std::numeric_limits<int>::max()})
    EXPECT_FALSE(answered(id)) << "a lease request for agent id " << id << " was taken";
  EXPECT_TRUE(gs->process().running()) << gs->log();
}

// 5. Heartbeats and status nobody signed make no MAV: none comes up, none is lost, nothing is
// re-planned.
TEST_F(GroundStationAttack, UnsignedHeartbeatsMakeNoPhantomMav) {
  start_mission_gs();
  std::vector<FakeMav> mavs = {FakeMav(1), FakeMav(2), FakeMav(3), FakeMav(7)};
  play(mavs, 3s);
  mavs[0].silent = mavs[3].silent = true;
  play(mavs, 6s);
  const std::string log = gs->log();
  for (int id : {1, 2, 3, 7}) {
    EXPECT_EQ(log.find("agent " + std::to_string(id) + " link up"), std::string::npos)
        << "MAV " << id << " came up on forged heartbeats\n"
        << log;
    EXPECT_EQ(log.find("agent " + std::to_string(id) + " appeared"), std::string::npos)
        << "MAV " << id;
    EXPECT_EQ(log.find("agent " + std::to_string(id) + " lost"), std::string::npos) << "MAV " << id;
  }
  for (int id : {2, 3})
    EXPECT_LE(watch->mission_ids[id].size(), 1u) << "MAV " << id << " was sent a re-plan";
  EXPECT_TRUE(gs->process().running()) << log;
}

}  // namespace
}  // namespace aerie::test::security
