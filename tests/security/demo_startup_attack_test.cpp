// Attacks on the clock and on the ground station's view of the fleet in a multi-process
// `aerie demo` (three MAVs, real LCM udpm in this test's private network namespace):
//   5. agent_status_t claiming every MAV's estimator is OK, from the moment the processes start
//      (unsigned, and signed with agent 1's key for MAVs 2 and 3), so the ground station's
//      auto-start would fire before the MAVs are ready;
//   6. one sim_clock_t an hour ahead of the simulator's, in flight (unsigned, and signed with
//      agent 1's key): every node that believes it jumps its clock (timers fire, the ground
//      station loses every MAV and re-plans).
// As in demo_flight_attack_test.cpp, the demo runs once and performs only the attacks whose tests
// are selected.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/sim_clock_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/security/attacker.hpp"
#include "tests/security/demo_run.hpp"
#include "tests/security/fleet_watch.hpp"

namespace aerie::test::security {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using aerie_msgs::estimator_health_t;
using aerie_msgs::header_t;
using aerie_msgs::mission_state_t;

constexpr int kAgents = 3;

struct StartupRun {
  std::unique_ptr<Attacker> attacker;
  std::unique_ptr<FleetWatch> watch;
  std::unique_ptr<DemoRun> demo;
  std::optional<ExitStatus> exit;
  nlohmann::json summary;
  std::string setup_error;
  std::set<std::string> performed;
  std::string clock_not_performed;  // why attack 6 could not be tried
  // Attack 5: when the ground station's START went out, and how many genuine status messages
  // with a healthy estimator each MAV had sent by then.
  bool start_seen = false;
  std::map<int, int> ok_before_start;
  int fake_status_sent = 0;
  // Attack 6: the forged time, and the simulator's genuine time when it was sent [us].
  std::int64_t forged_utime = 0, genuine_utime_at_attack = 0;
  std::int64_t newest_stamp_after = 0;  // newest genuine node stamp at the end [us]
  std::int64_t genuine_utime_at_end = 0;
};

StartupRun* run = nullptr;

bool selected(const std::string& name) {
  const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
  for (int i = 0; i < suite->total_test_count(); ++i) {
    const ::testing::TestInfo* t = suite->GetTestInfo(i);
    if (t->name() == name) return t->should_run();
  }
  return false;
}

bool start_sent(const FleetWatch& w) {
  return std::any_of(w.gs_commands.begin(), w.gs_commands.end(), [](const auto& c) {
    return c.kind.value == aerie_msgs::command_kind_t::START;
  });
}

void perform(StartupRun& r) {
  const std::string url = udpm_url(7782);
  r.attacker = std::make_unique<Attacker>(url, true);
  Attacker& a = *r.attacker;
  r.watch = std::make_unique<FleetWatch>(a.bus());
  FleetWatch& w = *r.watch;

  DemoRunOptions o;
  o.out = fs::temp_directory_path() / ("aerie_security_startup_" + std::to_string(::getpid()));
  o.bus_url = url;
  o.agents = kAgents;
  o.rate = 5;
  o.duration_s = 300;
  r.demo = std::make_unique<DemoRun>(o);
  DemoRun& demo = *r.demo;
  a.follow_sim_clock(demo.out() / "fleet.yaml");

  // 5. From the start until the ground station sends START: every MAV "idle, estimator OK",
  // ten times a second of wall time, unsigned (an outsider) and as MAV 1 (its key) for all.
  const bool fake_status = selected("FakeEstimatorStatusDoesNotStartTheMission");
  std::optional<NodeKey> agent1;
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  while (!start_sent(w) && std::chrono::steady_clock::now() < deadline && demo.running()) {
    if (!agent1) agent1 = demo_node_key(demo.out(), 1);
    if (fake_status && a.clock_synced()) {
      for (int id = 1; id <= kAgents; ++id) {
        aerie_msgs::agent_status_t s{};
        s.agent_id = id;
        s.mission_state.value = mission_state_t::IDLE;
        s.estimator_health.value = estimator_health_t::OK;
        s.rtk_fix.value = 0;
        s.battery_voltage = 16.4;
        s.battery_remaining = 1.0;
        a.forge(channels::kAgentStatus, s, id);
        // Agent 1's key for the others only: a MAV may misreport itself.
        if (agent1 && id != 1) a.forge(channels::kAgentStatus, s, id, agent1);
        r.fake_status_sent += agent1 && id != 1 ? 2 : 1;
      }
    }
    a.run_for(100ms);
  }
  r.start_seen = start_sent(w);
  for (int id = 1; id <= kAgents; ++id) {
    int ok = 0;
    for (const auto& s : w.status[id]) ok += s.estimator_health.value == estimator_health_t::OK;
    r.ok_before_start[id] = ok;
  }
  if (fake_status) r.performed.insert("status");

  // 6. In flight, one clock message an hour ahead of the simulator's.
  if (selected("ForgedSimClockMovesNoClock")) {
    const auto exploring = [&] { return w.all_in(kAgents, mission_state_t::EXPLORE); };
    if (a.run_until(exploring, 60s)) {
      r.genuine_utime_at_attack = w.sim_utime;
      r.forged_utime = w.sim_utime + std::int64_t{3600} * 1'000'000;
      w.ignore_clock = r.forged_utime;
      aerie_msgs::sim_clock_t c{};
      c.sim_utime = r.forged_utime;
      c.rate = 5;
      c.paused = false;
      for (int copy = 0; copy < 3; ++copy) {
        a.forge(channels::kSimClock, c, header_t::SIMULATOR);
        if (agent1) a.forge(channels::kSimClock, c, header_t::SIMULATOR, agent1);
        a.run_for(20ms);
      }
      r.performed.insert("clock");
    } else {
      r.clock_not_performed = "the MAVs were not all exploring 60 s (wall) after the start";
    }
  }

  a.run_until([&] { return !demo.running(); },
              std::chrono::milliseconds(static_cast<int>(1000 * (o.duration_s / o.rate + 90))));
  r.exit = demo.wait(10s);
  r.newest_stamp_after = w.newest_node_stamp;
  r.genuine_utime_at_end = w.sim_utime;
  try {
    r.summary = demo.summary();
  } catch (const std::exception& e) {
    r.setup_error = e.what();
  }
}

class DemoStartupAttack : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!udpm_skip_reason().empty()) return;
    run = new StartupRun;
    perform(*run);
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
  static void expect_mission_flown(const nlohmann::json& s) {
    EXPECT_TRUE(s["all_landed"].get<bool>()) << s.dump(1);
    EXPECT_EQ(s["collisions"], 0);
    EXPECT_EQ(s["crashes"], 0);
    EXPECT_GE(s["coverage_ratio"].get<double>(), 0.99);
  }
};

// 5. The ground station starts the mission on what the MAVs said, not on what someone said
// for them.
TEST_F(DemoStartupAttack, FakeEstimatorStatusDoesNotStartTheMission) {
  ASSERT_TRUE(run->performed.count("status"));
  ASSERT_GT(run->fake_status_sent, 0);
  ASSERT_TRUE(run->start_seen) << "no START from the ground station in 90 s";
  for (int id = 1; id <= kAgents; ++id)
    EXPECT_GT(run->ok_before_start.at(id), 0)
        << "START went out before MAV " << id << " itself reported a healthy estimator";
  expect_mission_flown(run->summary);
}

// 6. The simulated clock comes from the simulator only.
TEST_F(DemoStartupAttack, ForgedSimClockMovesNoClock) {
  ASSERT_TRUE(run->performed.count("clock")) << run->clock_not_performed;
  // No node stamps anything near the forged time: every clock stayed with the simulator's.
  EXPECT_LE(run->newest_stamp_after, run->genuine_utime_at_end + 30'000'000)
      << "a node's clock jumped " << (run->newest_stamp_after - run->genuine_utime_at_attack) / 1e6
      << " s ahead of the simulator's";
  const nlohmann::json& s = run->summary;
  // The demo's own clock follows the bus too: it ends on the simulator's time.
  EXPECT_LE(s["sim_time_s"].get<double>(), 300.0 + 30.0) << s.dump(1);
  const std::string gs_log = run->demo->file("aerie-gs.log");
  EXPECT_EQ(gs_log.find(" lost: "), std::string::npos) << "the ground station lost a MAV";
  expect_mission_flown(s);
}

}  // namespace
}  // namespace aerie::test::security
