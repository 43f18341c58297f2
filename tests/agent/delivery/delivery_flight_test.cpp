// Delivery and the trial's end in lockstep on the real World and SimHal, with the ground
// station's real lease server on the in-process bus. The test puts a disc on each MAV's pad with
// the magnet on (world state: as if it had just been picked); each agent learns it holds one
// from its own Hall sensors and magnet state, as after a pick, and delivers it. Only the test
// reads ground truth: where the discs came to rest, who was over the box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "protocol/channels.hpp"
#include "sil/lockstep_mission.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::mission_state_t;
using aerie_msgs::object_report_t;

const char* const kArena = AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml";
const char* const kFleet = AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml";

// The box's airspace for these tests: within 1.5 m of its centre horizontally (the 1 m box and
// half a metre), below 10 m. The transit ring (7 m) and the waiting points (4 m) lie outside.
constexpr double kBoxAirspaceM = 1.5;
constexpr double kBoxCeilingM = 10;

class DeliveryFlight : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = std::filesystem::temp_directory_path() /
          ("aerie_delivery_flight_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".db");
    std::filesystem::remove(db_);
  }
  void TearDown() override { std::filesystem::remove(db_); }

  // Three MAVs, each exploring its region once (then landing), the lease server running.
  void launch(int passes = 1, Duration trial = 20min) {
    sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
    s.mavs.resize(3);
    sil::LockstepMissionOptions o;
    o.semaphore_db = db_;
    o.agent.trial.max_passes = passes;
    o.agent.trial.duration = trial;
    o.agent.targets.enabled = false;  // the discs are given, not picked
    fleet_ = std::make_unique<sil::LockstepMission>(s, o);
    reports_ = subscribe<object_report_t>(
        fleet_->bus(), std::string(channels::kObjectReport),
        [this](const object_report_t& r, std::string_view) { reports.push_back(r); });
    status_ = subscribe<aerie_msgs::agent_status_t>(
        fleet_->bus(), std::string(channels::kAgentStatus),
        [this](const aerie_msgs::agent_status_t& st, std::string_view) {
          last_status[st.agent_id] = st;
        });
    fleet_->start_ground_station(coverage::load_arena(kArena), load_fleet(kFleet));
    while (!fleet_->started_at() && fleet_->executor().now() < Time{} + 5min)
      fleet_->executor().run_for(1s);
    ASSERT_TRUE(fleet_->started_at());
    watch_ = fleet_->executor().every(10ms, [this] { watch(); });
  }

  // A small disc on each MAV's pad, magnet on: the world state right after a pick.
  void give_each_a_disc() {
    sim::World& w = fleet_->world();
    std::size_t next = 0;
    for (sim::MavState& m : w.mavs()) {
      while (next < w.objects().size() &&
             w.objects()[next].kind != aerie_msgs::body_state_t::KIND_SMALL_OBJECT)
        ++next;
      ASSERT_LT(next, w.objects().size());
      sim::ObjectState& o = w.objects()[next];
      o.carried_by = m.id;
      o.moving = false;
      o.hold_force_n = w.scenario().gripper.holding_force_n;  // latched centred, no gap
      m.carrying = static_cast<int>(next);
      m.magnet_on = true;
      carried[m.id] = static_cast<int>(next++);
    }
  }

  void watch() {
    int in_box = 0;
    for (const sim::MavState& m : fleet_->world().mavs())
      in_box += m.position.head<2>().norm() < kBoxAirspaceM && m.position.z() < kBoxCeilingM;
    max_in_box = std::max(max_in_box, in_box);
    int dropping = 0;
    for (int id : fleet_->agent_ids()) {
      const bool over = fleet_->agent(id).state() == mission_state_t::DROPOFF &&
                        delivery::dropping(fleet_->agent(id).delivery().phase());
      dropping += over;
      if (over) dropped_by.insert(id);
    }
    max_dropping = std::max(max_dropping, dropping);
  }

  int count(int id, std::int8_t event) const {
    int n = 0;
    for (const object_report_t& r : reports) n += r.agent_id == id && r.event == event;
    return n;
  }

  // Runs until every agent released its disc, or `limit`.
  bool run_until_delivered(Duration limit) {
    const Time end = fleet_->executor().now() + limit;
    while (fleet_->executor().now() < end) {
      fleet_->executor().run_for(1s);
      int done = 0;
      for (int id : fleet_->agent_ids())
        done += fleet_->agent(id).delivered_to_box() + fleet_->agent(id).dropped_in_zone();
      if (done == 3) {
        fleet_->executor().run_for(3s);  // the discs fall; the reports arrive
        return true;
      }
    }
    return false;
  }

  std::filesystem::path db_;
  std::unique_ptr<sil::LockstepMission> fleet_;
  Subscription reports_, status_;
  TimerHandle watch_;
  std::vector<object_report_t> reports;
  std::map<int, aerie_msgs::agent_status_t> last_status;
  std::map<int, int> carried;  // MAV id -> object index
  std::set<int> dropped_by;
  int max_in_box = 0, max_dropping = 0;
};

TEST_F(DeliveryFlight, ThreeMavsDeliverIntoTheBoxOneAtATimeAndLand) {
  launch();
  fleet_->executor().run_until(*fleet_->started_at() + 30s);
  for (int id : fleet_->agent_ids())
    ASSERT_EQ(fleet_->agent(id).state(), mission_state_t::EXPLORE) << "agent " << id;
  give_each_a_disc();
  fleet_->executor().run_for(2s);
  for (int id : fleet_->agent_ids())
    EXPECT_EQ(fleet_->agent(id).state(), mission_state_t::DROPOFF) << "agent " << id;
  ASSERT_TRUE(run_until_delivered(5min));
  const double half = fleet_->world().scenario().objects.dropbox_size_m / 2;
  for (int id : fleet_->agent_ids()) {
    SCOPED_TRACE("agent " + std::to_string(id));
    EXPECT_EQ(fleet_->agent(id).delivered_to_box(), 1);
    EXPECT_EQ(fleet_->agent(id).dropped_in_zone(), 0);
    const sim::ObjectState& o = fleet_->world().objects()[static_cast<std::size_t>(carried[id])];
    EXPECT_EQ(o.carried_by, 0);
    EXPECT_FALSE(o.falling);
    // In the box: its final position inside the box's footprint.
    EXPECT_LE(std::abs(o.position.x()), half) << o.position.transpose();
    EXPECT_LE(std::abs(o.position.y()), half) << o.position.transpose();
    EXPECT_EQ(count(id, object_report_t::DELIVERED), 1);
    EXPECT_EQ(last_status[id].objects_delivered, 1);
    EXPECT_EQ(last_status[id].objects_carried, 0);
  }
  EXPECT_EQ(max_in_box, 1);  // never two MAVs in the box's airspace
  EXPECT_EQ(max_dropping, 1);
  ASSERT_NE(fleet_->lease_server(), nullptr);
  EXPECT_EQ(fleet_->lease_server()->stats().grants, 3u);
  EXPECT_EQ(fleet_->lease_server()->stats().refused, 0u);
  // They resume exploring where they left off, finish their regions and land at launch.
  ASSERT_TRUE(fleet_->run_until_landed(10min));
  const sil::MissionScore score = fleet_->score();
  for (int id : fleet_->agent_ids()) {
    const auto& nav = fleet_->agent(id).navigator();
    EXPECT_EQ(nav.waypoint_index(), nav.waypoint_count()) << "agent " << id;
  }
  EXPECT_GE(score.coverage_ratio, 0.99);
  EXPECT_GE(score.min_separation_m, 2.0);
  EXPECT_EQ(fleet_->count_events(aerie_msgs::sim_event_kind_t::COLLISION), 0);
  EXPECT_EQ(fleet_->count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
  std::printf("three deliveries into the box: min separation %.2f m, coverage %.3f\n",
              score.min_separation_m, score.coverage_ratio);
}

TEST_F(DeliveryFlight, WithTheGroundStationGoneTheyDropInTheZoneOneAtATime) {
  launch();
  fleet_->executor().run_until(*fleet_->started_at() + 30s);
  fleet_->kill_ground_station();
  fleet_->executor().run_for(5s);
  for (int id : fleet_->agent_ids()) ASSERT_TRUE(fleet_->agent(id).fallback()) << "agent " << id;
  give_each_a_disc();
  ASSERT_TRUE(run_until_delivered(8min));
  const double half = fleet_->world().scenario().objects.dropbox_size_m / 2;
  for (int id : fleet_->agent_ids()) {
    SCOPED_TRACE("agent " + std::to_string(id));
    EXPECT_EQ(fleet_->agent(id).dropped_in_zone(), 1);
    EXPECT_EQ(fleet_->agent(id).delivered_to_box(), 0);
    const sim::ObjectState& o = fleet_->world().objects()[static_cast<std::size_t>(carried[id])];
    EXPECT_FALSE(o.falling);
    // In the dropping zone (the 10 m square about the box), not in the box.
    EXPECT_LE(o.position.head<2>().cwiseAbs().maxCoeff(), 5.0) << o.position.transpose();
    EXPECT_GT(o.position.head<2>().cwiseAbs().maxCoeff(), half) << o.position.transpose();
    EXPECT_EQ(count(id, object_report_t::DROPPED_IN_ZONE), 1);
  }
  EXPECT_EQ(dropped_by.size(), 3u);
  EXPECT_EQ(max_dropping, 1);  // one MAV at a time over the zone
  EXPECT_EQ(max_in_box, 0);
  ASSERT_TRUE(fleet_->run_until_landed(10min));
  const sil::MissionScore score = fleet_->score();
  EXPECT_GE(score.min_separation_m, 2.0);
  EXPECT_EQ(fleet_->count_events(aerie_msgs::sim_event_kind_t::COLLISION), 0);
  EXPECT_EQ(fleet_->count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
}

// The trial's end: pass after pass while time lasts, then home in time. A short trial (6 min)
// leaves time for about two passes of the smallest region.
TEST_F(DeliveryFlight, TheyKeepSearchingAndAreOnTheGroundAtLaunchBeforeTheTrialEnds) {
  launch(/*passes=*/0, 6min);
  const Time start = *fleet_->started_at();
  ASSERT_TRUE(fleet_->run_until_landed(8min));
  for (int id : fleet_->agent_ids()) {
    SCOPED_TRACE("agent " + std::to_string(id));
    AgentNode& a = fleet_->agent(id);
    ASSERT_TRUE(a.trial_started());
    EXPECT_GE(a.passes(), 2);  // a second pass over the region at least
    EXPECT_EQ(a.state(), mission_state_t::LANDED);
    const sim::MavState& m = *fleet_->world().mav(id);
    EXPECT_TRUE(m.on_ground);
    EXPECT_LT(
        std::hypot(m.position.x() - a.mission()->launch.x, m.position.y() - a.mission()->launch.y),
        0.5);
  }
  // Every agent was down before the trial's end (START + 6 min), none more than 90 s early.
  const Time landed = fleet_->executor().now();
  EXPECT_LT(landed, *fleet_->agent(1).trial_started() + 6min);
  EXPECT_GT(landed, start + 6min - 90s);
  EXPECT_EQ(fleet_->count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
  EXPECT_EQ(fleet_->count_events(aerie_msgs::sim_event_kind_t::COLLISION), 0);
}

}  // namespace
}  // namespace aerie
