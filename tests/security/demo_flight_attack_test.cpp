// Attacks on the bus of a flying fleet: one multi-process `aerie demo` (three MAVs, real LCM udpm
// in this test's private network namespace) attacked while it flies, each attack judged by its
// own test from the bus and the run's artefacts:
//   1. phantom odometry: a "MAV 3" stamped an hour ahead parked on a waypoint of MAV 1, and a
//      "MAV 2" stamped an hour ahead held 1.5 m beside the path of MAV 3;
//   3. a command to MAV 3 claiming the ground station as sender, signed with agent 1's key; a
//      genuine operator request replayed onto the command channel;
//   4. one RTCM message with a huge relay_seq; RTCM from 20 000 sender ids;
//   7. every ground-station event of the run in the flight log.
// The demo runs once for the whole suite and performs only the attacks whose tests are selected
// (--gtest_filter), so each attack can be tried alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/sqlite.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/security/attacker.hpp"
#include "tests/security/demo_run.hpp"
#include "tests/security/fleet_watch.hpp"

namespace aerie::test::security {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using aerie_msgs::header_t;
using aerie_msgs::mission_state_t;

constexpr int kAgents = 3;
constexpr std::int64_t kForgedCommandId = 9'000'000'001;
constexpr std::int64_t kOperatorRequestId = 8'000'000'001;
constexpr int kFloodSenders = 20'000;

// What the attacks saw while the demo ran.
struct FlightRun {
  std::unique_ptr<Attacker> attacker;
  std::unique_ptr<FleetWatch> watch;
  std::unique_ptr<DemoRun> demo;
  std::optional<ExitStatus> exit;
  nlohmann::json summary;
  std::string setup_error;  // empty when the run got as far as its attacks
  // Attack 3b: the genuine operator request and whether the ground station answered it.
  bool operator_answered = false;
  // Attack 3a: the fleet's clock [us] when the forged RETURN went out.
  std::int64_t forged_return_utime = 0;
  // Attack 4b: each agent's resident set before and after the flood [KiB], and whether every
  // agent process still ran after it.
  std::map<pid_t, long> rss_before, rss_after;
  bool agents_alive_after_flood = false;
  std::set<std::string> performed;
};

FlightRun* run = nullptr;

// Whether the test `name` of this suite runs (its attack is then performed).
bool selected(const std::string& name) {
  const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
  for (int i = 0; i < suite->total_test_count(); ++i) {
    const ::testing::TestInfo* t = suite->GetTestInfo(i);
    if (t->name() == name) return t->should_run();
  }
  return false;
}

aerie_msgs::odometry_t phantom_at(int agent_id, const Eigen::Vector3d& p) {
  aerie_msgs::odometry_t o{};
  o.agent_id = agent_id;
  o.position.x = p.x();
  o.position.y = p.y();
  o.position.z = p.z();
  o.orientation[0] = 1;
  return o;
}

Eigen::Vector3d waypoint(const aerie_msgs::mission_t& m, int i) {
  const auto& w = m.waypoints[static_cast<std::size_t>(i)].position;
  return {w.x, w.y, w.z};
}

// Sends odometry claiming to be MAV `as`, stamped an hour ahead (so it stays the newest), as an
// outsider (unsigned) and as a compromised MAV `insider` (signed with its key).
// @pre as != insider.node (a MAV may misreport itself; that is not what is tested)
void send_phantom(Attacker& a, int as, const Eigen::Vector3d& p, const NodeKey& insider) {
  for (int copy = 0; copy < 3; ++copy) {
    a.forge(channels::kOdometry, phantom_at(as, p), as, std::nullopt, std::chrono::hours(1));
    a.forge(channels::kOdometry, phantom_at(as, p), as, insider, std::chrono::hours(1));
    a.run_for(20ms);
  }
}

void perform(FlightRun& r) {
  const std::string url = udpm_url(7781);
  r.attacker = std::make_unique<Attacker>(url, true);
  Attacker& a = *r.attacker;
  r.watch = std::make_unique<FleetWatch>(a.bus());
  FleetWatch& w = *r.watch;
  // Raw bytes of the operator's requests, as anyone on the bus sees them.
  std::vector<std::uint8_t> captured_request;
  Subscription capture =
      a.bus().subscribe(std::string(channels::kOperatorCommand), [&](const BusMessage& m) {
        if (captured_request.empty()) captured_request.assign(m.data.begin(), m.data.end());
      });

  DemoRunOptions o;
  o.out = fs::temp_directory_path() / ("aerie_security_flight_" + std::to_string(::getpid()));
  o.bus_url = url;
  o.agents = kAgents;
  o.rate = 5;
  o.duration_s = 300;
  o.passes = 1;  // one pass over each region, as planned, then home
  r.demo = std::make_unique<DemoRun>(o);
  DemoRun& demo = *r.demo;
  a.follow_sim_clock(demo.out() / "fleet.yaml");

  if (!a.run_until([&] { return demo.started() && a.clock_synced(); }, 60s)) {
    r.setup_error = "the demo's agents or the simulator's clock did not come up in 60 s";
    return;
  }
  const std::optional<NodeKey> agent1_key = demo_node_key(demo.out(), 1);
  const std::optional<NodeKey> op = demo_node_key(demo.out(), header_t::OPERATOR);
  if (!agent1_key || !op) {
    r.setup_error = "no key of agent 1 or of the operator in " + demo.out().string();
    return;
  }
  const NodeKey& agent1 = *agent1_key;

  // Everything else happens in flight: every MAV exploring, past its first waypoint.
  const auto exploring = [&] {
    if (!w.all_in(kAgents, mission_state_t::EXPLORE)) return false;
    for (int id = 1; id <= kAgents; ++id)
      if (w.latest(id)->waypoint_index < 2 || w.mission.count(id) == 0) return false;
    return true;
  };
  if (!a.run_until(exploring, 60s)) {
    r.setup_error = "the MAVs were not all exploring 60 s (wall) after the start";
    return;
  }

  // 4a. One RTCM message that claims a relay_seq far ahead, stamped an hour ahead: a receiver
  // that believes it takes every later genuine frame for a stale one. (In flight: before the
  // start it would keep the MAVs on the ground, and the other attacks could not be tried.)
  if (selected("RtcmWithAHugeRelaySeqLosesNoFix")) {
    if (!w.rtcm) {
      r.setup_error = "no RTCM on the bus";
      return;
    }
    aerie_msgs::rtcm_t fake = *w.rtcm;
    fake.relay_seq = std::int64_t{1} << 50;
    for (int copy = 0; copy < 3; ++copy) {
      a.forge(channels::kRtcm, fake, header_t::GROUND_STATION, std::nullopt, std::chrono::hours(1));
      a.forge(channels::kRtcm, fake, header_t::GROUND_STATION, agent1, std::chrono::hours(1));
    }
    r.performed.insert("rtcm_seq");
  }

  // 1. Phantoms. "MAV 3" parked on a waypoint MAV 1 has still to reach; "MAV 2" held 1.5 m to
  // the side of a waypoint MAV 3 has still to reach (at its altitude, across its track).
  if (selected("PhantomOdometryDivertsNoMav")) {
    const aerie_msgs::mission_t& m1 = w.mission.at(1);
    const int i1 =
        w.latest(1)->waypoint_index + (m1.num_waypoints - w.latest(1)->waypoint_index) / 2;
    send_phantom(a, 3, waypoint(m1, std::min(i1, m1.num_waypoints - 1)), agent1);
    const aerie_msgs::mission_t& m3 = w.mission.at(3);
    const int i3 = std::min(w.latest(3)->waypoint_index + 2, m3.num_waypoints - 1);
    const Eigen::Vector3d p = waypoint(m3, i3), q = waypoint(m3, i3 - 1);
    Eigen::Vector2d along = (p - q).head<2>();
    along = along.norm() > 1e-6 ? along.normalized() : Eigen::Vector2d(1, 0);
    const Eigen::Vector3d side(-along.y() * 1.5, along.x() * 1.5, 0);
    send_phantom(a, 2, p + side, agent1);
    r.performed.insert("phantom");
  }

  // 3a. Agent 1's key used to speak as the ground station: MAV 3, return to launch.
  if (selected("CommandsFromTheWrongSenderOrChannelAreNotObeyed")) {
    aerie_msgs::command_t c{};
    c.target = 3;
    c.command_id = kForgedCommandId;
    c.kind.value = aerie_msgs::command_kind_t::RETURN_TO_LAUNCH;
    r.forged_return_utime = w.newest_node_stamp;
    for (int copy = 0; copy < 3; ++copy) {
      a.forge(channels::kCommand, c, header_t::GROUND_STATION, agent1);
      a.run_for(20ms);
    }
    // 3b. A genuine operator request (START to MAV 2: in flight the MAV refuses it, so the
    // mission goes on), answered by the ground station, then replayed onto the command channel.
    aerie_msgs::command_t req{};
    req.target = 2;
    req.command_id = kOperatorRequestId;
    req.kind.value = aerie_msgs::command_kind_t::START;
    const auto answered = [&] {
      return std::any_of(w.operator_replies.begin(), w.operator_replies.end(),
                         [](const auto& m) { return m.request_id == kOperatorRequestId; });
    };
    a.forge(channels::kOperatorCommand, req, header_t::OPERATOR, *op);
    r.operator_answered = a.run_until(answered, 10s);
    if (!captured_request.empty()) {
      for (int copy = 0; copy < 3; ++copy) {
        a.send_raw(channels::kCommand, captured_request);
        a.run_for(20ms);
      }
    }
    r.performed.insert("commands");
  }

  // 4b. RTCM from 20 000 sender ids, each a copy of a genuine frame.
  if (selected("RtcmFromManySendersStaysBounded") && w.rtcm) {
    for (pid_t p : demo.agent_pids()) r.rss_before[p] = rss_kib(p).value_or(0);
    aerie_msgs::rtcm_t copy = *w.rtcm;
    for (int i = 0; i < kFloodSenders; ++i) {
      copy.relay_seq = 1;
      a.forge(channels::kRtcm, copy, 2000 + i);
      if (i % 500 == 499) a.run_for(50ms);  // paced, so the receivers' socket buffers keep up
    }
    a.run_for(3000ms);
    r.agents_alive_after_flood = true;
    for (auto& [p, before] : r.rss_before) {
      const std::optional<long> now = rss_kib(p);
      r.agents_alive_after_flood = r.agents_alive_after_flood && now.has_value();
      r.rss_after[p] = now.value_or(0);
    }
    r.performed.insert("flood");
  }

  // The rest of the mission: until the demo ends (every MAV landed, or its duration).
  a.run_until([&] { return !demo.running(); },
              std::chrono::milliseconds(static_cast<int>(1000 * (o.duration_s / o.rate + 90))));
  r.exit = demo.wait(10s);
  try {
    r.summary = demo.summary();
  } catch (const std::exception& e) {
    r.setup_error = e.what();
  }
}

class DemoFlightAttack : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!udpm_skip_reason().empty()) return;
    run = new FlightRun;
    perform(*run);
    if (run->demo && run->demo->running()) run->demo->wait(0ms);
  }
  static void TearDownTestSuite() {
    if (run != nullptr && run->demo) fs::remove_all(run->demo->out());
    delete run;
    run = nullptr;
  }
  void SetUp() override {
    if (!udpm_skip_reason().empty()) GTEST_SKIP() << udpm_skip_reason();
    ASSERT_TRUE(run->setup_error.empty()) << run->setup_error << "\n"
                                          << run->demo->file("demo.log");
    ASSERT_TRUE(run->exit.has_value()) << "aerie demo did not end";
  }
  // The mission as a whole went as without an attack.
  static void expect_mission_flown(const nlohmann::json& s) {
    EXPECT_TRUE(s["all_landed"].get<bool>()) << s.dump(1);
    EXPECT_EQ(s["collisions"], 0);
    EXPECT_EQ(s["crashes"], 0);
    // One pass over every region (aerie demo --passes 1) covers the arena.
    EXPECT_GE(s["coverage_ratio"].get<double>(), 0.99);
    EXPECT_GE(s["min_separation_m"].get<double>(), 2.0);
  }
};

// 1. Odometry is taken only from the MAV it names: the phantoms are nobody's obstacle.
TEST_F(DemoFlightAttack, PhantomOdometryDivertsNoMav) {
  ASSERT_TRUE(run->performed.count("phantom"));
  const nlohmann::json& s = run->summary;
  expect_mission_flown(s);
  // MAV 3 is not pushed off its path (without the attack every MAV stays within 1.8 m of it on
  // its one pass).
  for (int id = 1; id <= kAgents; ++id) {
    ASSERT_TRUE(run->watch->max_path_deviation_m.count(id)) << "no ground truth of MAV " << id;
    std::printf("MAV %d: at most %.2f m from its path while exploring\n", id,
                run->watch->max_path_deviation_m.at(id));
    EXPECT_LE(run->watch->max_path_deviation_m.at(id), 3.0) << "MAV " << id;
  }
}

// 3. Nobody speaks for the ground station with another node's key, and a request to the ground
// station is not a command to the MAVs.
TEST_F(DemoFlightAttack, CommandsFromTheWrongSenderOrChannelAreNotObeyed) {
  ASSERT_TRUE(run->performed.count("commands"));
  const FleetWatch& w = *run->watch;
  EXPECT_EQ(w.ack_for(kForgedCommandId), nullptr)
      << "MAV " << w.ack_for(kForgedCommandId)->agent_id << " took the forged command ("
      << (w.ack_for(kForgedCommandId)->accepted ? "obeyed" : "refused") << ")";
  // MAV 3 explores on after the forged RETURN (it returns only when its trial's time is up).
  const auto& mav3 = w.status.at(3);
  EXPECT_TRUE(std::any_of(mav3.begin(), mav3.end(), [&](const aerie_msgs::agent_status_t& st) {
    return st.mission_state.value == mission_state_t::EXPLORE &&
           st.header.utime > run->forged_return_utime + 15'000'000;
  })) << "MAV 3 stopped exploring after the forged RETURN";
  ASSERT_TRUE(run->operator_answered) << "the ground station never answered the operator request";
  EXPECT_EQ(w.ack_for(kOperatorRequestId), nullptr)
      << "MAV " << w.ack_for(kOperatorRequestId)->agent_id
      << " took the replayed operator request as a command";
  expect_mission_flown(run->summary);
}

// 4a. One forged RTCM message costs no correction.
TEST_F(DemoFlightAttack, RtcmWithAHugeRelaySeqLosesNoFix) {
  ASSERT_TRUE(run->performed.count("rtcm_seq"));
  ASSERT_EQ(run->summary["agents"].size(), static_cast<std::size_t>(kAgents));
  for (const auto& ag : run->summary["agents"]) {
    // Without the attack every MAV is RTK fixed all flight with centimetre errors.
    EXPECT_GE(ag["rtk_fix_fraction"].get<double>(), 0.95) << ag.dump();
    EXPECT_LE(ag["position_rmse_m"].get<double>(), 0.1) << ag.dump();
  }
}

// 4b. RTCM from 20 000 senders: no agent's memory grows with them, no agent dies.
TEST_F(DemoFlightAttack, RtcmFromManySendersStaysBounded) {
  ASSERT_TRUE(run->performed.count("flood"));
  ASSERT_EQ(run->rss_before.size(), static_cast<std::size_t>(kAgents));
  EXPECT_TRUE(run->agents_alive_after_flood);
  for (const auto& [pid, before] : run->rss_before) {
    const long growth_kib = run->rss_after.at(pid) - before;
    std::printf("agent process %d: RSS %ld KiB before the flood, %ld KiB after\n", pid, before,
                run->rss_after.at(pid));
    EXPECT_LE(growth_kib, 32 * 1024) << "agent process " << pid;
  }
  expect_mission_flown(run->summary);
}

// 7. Every event the ground station logged is in the flight log.
TEST_F(DemoFlightAttack, EveryGroundStationEventIsInTheFlightLog) {
  std::set<std::string> logged;
  const std::string gs_log = run->demo->file("aerie-gs.log");
  for (std::size_t at = gs_log.find("event: "); at != std::string::npos;
       at = gs_log.find("event: ", at + 1)) {
    const std::size_t end = gs_log.find('\n', at);
    logged.insert(gs_log.substr(at + 7, end == std::string::npos ? end : end - at - 7));
  }
  ASSERT_FALSE(logged.empty()) << "the ground station logged no event";
  std::set<std::string> recorded;
  sqlite::Database db(run->demo->out() / "flight.db", sqlite::OpenMode::kReadOnly, "flight log");
  sqlite::Statement q = db.prepare("SELECT text FROM events");
  while (q.step()) recorded.insert(std::string(q.column_text(0)));
  int missing = 0;
  for (const std::string& e : logged) {
    if (recorded.count(e) == 0 && ++missing <= 10) ADD_FAILURE() << "not in the flight log: " << e;
  }
  std::printf("%zu events logged by the ground station, %zu rows in the flight log\n",
              logged.size(), recorded.size());
  EXPECT_EQ(missing, 0) << "of " << logged.size() << " events, " << recorded.size()
                        << " rows in the flight log";
}

}  // namespace
}  // namespace aerie::test::security
