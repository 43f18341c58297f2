// The fleet rebuilt from a flight log: on a synthetic flight written by the real Recorder (every
// rule of groundstation/logged_fleet.hpp at chosen times), and on a real lockstep mission recorded
// as `aerie demo --lockstep` records it, against the live FleetView's own snapshots taken during
// the run.
#include "groundstation/logged_fleet.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/flight_log.hpp"
#include "sil/lockstep_mission.hpp"
#include "synthetic_flight.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using test::kFlightStart;

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() /
         ("aerie_logged_fleet_" + std::to_string(::getpid()) + "_" + name + ".db");
}

class SyntheticFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new fs::path(temp_file("synthetic"));
    test::write_synthetic_flight(*file_);
  }
  static void TearDownTestSuite() {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(file_->string() + suffix);
    delete file_;
  }
  static fs::path* file_;
  TelemetryDb db_ = open_log(*file_);
  LoggedFleet fleet_{db_, LoggedFleetOptions{.flight = 1}};

  FleetSnapshot at(double s) const { return fleet_.snapshot_at(kFlightStart + from_seconds(s)); }
};
fs::path* SyntheticFlight::file_ = nullptr;

TEST_F(SyntheticFlight, SpansTheFlightAndSkipsTheForgedOdometry) {
  EXPECT_EQ(fleet_.start(), kFlightStart);
  EXPECT_GE(fleet_.end(), kFlightStart + 20s);  // the recorder closed the flight after its last row
  EXPECT_LT(fleet_.end(), kFlightStart + 21s);
  EXPECT_TRUE(fleet_.has_plan());
  EXPECT_EQ(fleet_.stats().skipped, 1u);  // agent 2 speaking for agent 1
  // Heartbeat, status and odometry of agent 1 at 101 times and of agent 2 at 50, three missions,
  // an ack, the forged odometry, two grants and a release.
  EXPECT_EQ(fleet_.stats().rows, 101u * 3 + 50u * 3 + 3 + 1 + 1 + 2 + 1);
}

TEST_F(SyntheticFlight, PositionsAreTheNewestOdometryRowUpToTheTime) {
  for (double t : {0.0, 0.1, 3.1, 3.15, 7.3, 12.0, 19.9, 20.0}) {
    const FleetSnapshot s = at(t);
    const MavView* m1 = s.mav(1);
    ASSERT_NE(m1, nullptr) << t;
    const double newest = std::floor(t / 0.2 + 1e-9) * 0.2;  // odometry every 200 ms from 0
    EXPECT_NEAR(m1->position.x(), 1 + newest, 1e-9) << t;    // never the forged -99
    EXPECT_DOUBLE_EQ(m1->position.y(), 2);
    EXPECT_NEAR(*m1->odometry_age_s, t - newest, 1e-6) << t;
    EXPECT_EQ(s.at, kFlightStart + from_seconds(t));
  }
  // Agent 2 stopped at 10 s: its last row stays.
  EXPECT_NEAR(at(15).mav(2)->position.x(), 2 + 9.8, 1e-9);
  EXPECT_EQ(fleet_.position_at(2, kFlightStart + 15s)->x(), 2 + 9.8);
  EXPECT_FALSE(fleet_.position_at(7, kFlightStart + 15s));
}

TEST_F(SyntheticFlight, LinksGoUpAndAreLostAfterThreeSilentSeconds) {
  // MAV 3 has a mission (the fleet knew it) but is never heard.
  const FleetSnapshot s0 = at(0.05);
  ASSERT_EQ(s0.mavs.size(), 3u);
  EXPECT_EQ(s0.mav(1)->link, LinkState::kUp);
  EXPECT_EQ(s0.mav(3)->link, LinkState::kNeverHeard);
  EXPECT_FALSE(s0.mav(3)->link_age_s);
  EXPECT_EQ(at(12.7).mav(2)->link, LinkState::kUp);    // 2.9 s after its last status
  EXPECT_EQ(at(13.0).mav(2)->link, LinkState::kLost);  // 3.2 s
  EXPECT_NEAR(*at(13.0).mav(2)->link_age_s, 3.2, 1e-6);
  const FleetSnapshot s = at(13.0);
  EXPECT_EQ(s.totals.mavs, 3);
  EXPECT_EQ(s.totals.up, 1);
  EXPECT_EQ(s.totals.lost, 1);
  EXPECT_EQ(s.totals.never_heard, 1);
}

TEST_F(SyntheticFlight, StatusMissionsAndAcks) {
  const FleetSnapshot s0 = at(0.3);
  EXPECT_EQ(s0.mav(1)->mission_state, "IDLE");
  EXPECT_EQ(s0.mav(1)->mission_sent, 0);  // sent at 0.5 s
  const FleetSnapshot s1 = at(0.7);
  EXPECT_EQ(s1.mav(1)->mission_sent, 101);
  EXPECT_FALSE(s1.mav(1)->mission_acked);  // acknowledged at 1 s
  const FleetSnapshot s2 = at(6);
  EXPECT_TRUE(s2.mav(1)->mission_acked);
  EXPECT_FALSE(s2.mav(3)->mission_acked);
  EXPECT_EQ(s2.mav(1)->mission_state, "EXPLORE");
  EXPECT_EQ(s2.mav(1)->mission_id, 101);
  EXPECT_EQ(s2.mav(1)->waypoint_index, 1);
  EXPECT_NEAR(s2.mav(1)->battery_remaining, 0.94, 1e-9);
  EXPECT_EQ(s2.totals.exploring, 2);
  EXPECT_EQ(s2.totals.missions_acked, 1);
  EXPECT_EQ(s2.totals.waypoints_total, 4);
}

TEST_F(SyntheticFlight, ThePlanIsTheMissionsSentUpToTheTime) {
  const auto before = fleet_.plan_at(kFlightStart + 100ms);
  ASSERT_TRUE(before);
  EXPECT_TRUE(before->missions.empty());
  EXPECT_EQ(before->arena.boundary.outer.size(), 4u);  // the first mission's arena, from the start
  const auto p = fleet_.plan_at(kFlightStart + 5s);
  ASSERT_TRUE(p);
  ASSERT_EQ(p->missions.size(), 3u);
  const LoggedMission& m2 = p->missions.at(2);
  EXPECT_EQ(m2.mission_id, 102);
  EXPECT_DOUBLE_EQ(m2.altitude_m, 6);
  ASSERT_EQ(m2.path.size(), 2u);
  EXPECT_DOUBLE_EQ(m2.path[1].x(), 20);
  EXPECT_DOUBLE_EQ(m2.path[1].y(), 20);
  EXPECT_DOUBLE_EQ(m2.launch.x(), 2);
  ASSERT_EQ(m2.regions.size(), 1u);
  EXPECT_TRUE(p->missions.at(1).acked);
  EXPECT_EQ(p->replans, 0);
  ASSERT_EQ(p->arena.keepouts.size(), 1u);
  EXPECT_EQ(p->arena.keepouts[0].name, "DZ");
  ASSERT_TRUE(p->arena.dropbox);
  EXPECT_DOUBLE_EQ(p->arena.dropbox->y(), 12);
  EXPECT_EQ(p->arena.launches.size(), 3u);
  EXPECT_NE(p->signature, fleet_.plan_at(kFlightStart + 700ms)->signature);  // acked since
}

TEST_F(SyntheticFlight, TheDropBoxHolderFollowsGrantsReleasesAndLeaseEnds) {
  EXPECT_FALSE(at(3.9).semaphore_holder);
  EXPECT_EQ(at(4.5).semaphore_holder, 1);
  EXPECT_TRUE(at(4.5).mav(1)->semaphore_holder);
  EXPECT_FALSE(at(6.5).semaphore_holder);  // released
  EXPECT_EQ(at(10.9).semaphore_holder, 2);
  EXPECT_FALSE(at(11.1).semaphore_holder);  // the lease ended
}

TEST_F(SyntheticFlight, EventsUpToTheTimeNumberedInFlightOrder) {
  const FleetSnapshot s = at(7.5);
  ASSERT_EQ(s.events.size(), 8u);  // ticks 0..7
  EXPECT_EQ(s.events_total, 8u);
  EXPECT_EQ(s.events.front().seq, 1u);
  EXPECT_EQ(s.events.back().seq, 8u);
  EXPECT_EQ(s.events.back().text, "tick 7");
  EXPECT_EQ(s.events.back().level, EventLevel::kWarning);
  EXPECT_EQ(s.events.front().level, EventLevel::kInfo);
}

TEST_F(SyntheticFlight, TimesOutsideTheFlightAreClamped) {
  EXPECT_EQ(fleet_.snapshot_at(kFlightStart - 10s).at, kFlightStart);
  EXPECT_EQ(fleet_.snapshot_at(kFlightStart + 1h).at, fleet_.end());
}

TEST(LoggedFleet, AnUnknownFlightIsRefused) {
  const fs::path file = temp_file("unknown");
  test::write_synthetic_flight(file);
  const TelemetryDb db = open_log(file);
  EXPECT_THROW(LoggedFleet(db, LoggedFleetOptions{.flight = 2}), std::runtime_error);
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(file.string() + suffix);
}

// A lockstep mission recorded as `aerie demo --lockstep` does; the live view's snapshots, taken
// every 0.75 s of simulated time, against the log's at the same times.
TEST(LoggedFleet, ShowsWhatTheLiveFleetViewShowedDuringARecordedMission) {
  const fs::path file = temp_file("lockstep");
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(file.string() + suffix);
  std::vector<std::shared_ptr<const FleetSnapshot>> live;
  {
    sil::LockstepMissionOptions mo;
    std::unique_ptr<Recorder> recorder;
    mo.on_gs_event = [&recorder](const Event& e) {
      if (recorder) recorder->record_event(e.agent, name_of(e.level), e.text);
    };
    sil::LockstepMission mission(sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml"),
                                 mo);
    RecorderOptions ro;
    ro.database = file;
    ro.checkpoint_pages = 0;
    recorder = std::make_unique<Recorder>(mission.bus(), mission.executor(), ro);
    mission.start_ground_station(
        coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml"),
        load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml"));
    TimerHandle sample = mission.executor().every(750ms, [&] {
      if (FleetView* v = mission.fleet_view()) live.push_back(v->snapshot());
    });
    mission.run_until_landed(60s);
    recorder.reset();
  }
  const TelemetryDb db = open_log(file);
  const LoggedFleet fleet(db, LoggedFleetOptions{.flight = 1});
  EXPECT_EQ(fleet.stats().skipped, 0u);
  ASSERT_GT(live.size(), 60u);
  const auto same = [](const MavView& a, const MavView& b) {
    return a.id == b.id && a.link == b.link && a.mission_state == b.mission_state &&
           a.mission_id == b.mission_id && a.mission_sent == b.mission_sent &&
           a.mission_acked == b.mission_acked && a.waypoint_index == b.waypoint_index &&
           a.waypoint_count == b.waypoint_count && a.battery_remaining == b.battery_remaining &&
           a.rtk_fix == b.rtk_fix && a.rtk_satellites == b.rtk_satellites &&
           a.estimator_health == b.estimator_health && a.objects_carried == b.objects_carried &&
           a.objects_delivered == b.objects_delivered && a.has_odometry == b.has_odometry &&
           a.position == b.position && a.velocity == b.velocity &&
           a.semaphore_holder == b.semaphore_holder && a.score_delivered == b.score_delivered;
  };
  std::size_t compared = 0, moving = 0;
  for (const auto& l : live) {
    if (l->version == 0) continue;  // before the view's first rebuild
    // The view was rebuilt at l->at; a row stamped at that very instant may have come before or
    // after the rebuild (the log cannot tell), so each row must be the log's at l->at or just
    // before it.
    const FleetSnapshot r1 = fleet.snapshot_at(l->at);
    const FleetSnapshot r0 = fleet.snapshot_at(l->at - 1us);
    const std::string when = std::to_string(to_seconds(l->at - fleet.start())) + " s";
    ASSERT_EQ(r1.mavs.size(), l->mavs.size()) << when;
    for (std::size_t i = 0; i < l->mavs.size(); ++i) {
      const MavView& a = l->mavs[i];
      EXPECT_TRUE(same(a, r1.mavs[i]) || same(a, r0.mavs[i]))
          << "MAV " << a.id << " at " << when << ": live " << a.mission_state << " ("
          << a.position.transpose() << "), log " << r1.mavs[i].mission_state << " ("
          << r1.mavs[i].position.transpose() << ")";
      if (a.velocity.norm() > 0.5) ++moving;
    }
    EXPECT_TRUE(r1.semaphore_holder == l->semaphore_holder ||
                r0.semaphore_holder == l->semaphore_holder)
        << when;
    ++compared;
  }
  EXPECT_GT(compared, 60u);
  EXPECT_GT(moving, 30u);  // the comparison covered flight, not only the pads
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(file.string() + suffix);
}

}  // namespace
}  // namespace aerie
