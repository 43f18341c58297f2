// The ground station composed from options, in lockstep as a simulation runs it: missions planned
// and acknowledged by test agents, an in-process RTCM feed out on both links with its health on
// the bus, the semaphore server, every event through the hook, and nothing left running once it
// is destroyed. And the composition aerie-gs makes without an arena; inconsistent options refused.
#include "groundstation/ground_station.hpp"

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/rtcm3.hpp"
#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

// The ground station's key and the test roster, nothing else.
GroundStationOptions keyed() {
  GroundStationOptions o;
  o.key = simulation_key(kGs);
  o.roster = roster();
  return o;
}

GroundStationOptions simulated(const std::filesystem::path& dir) {
  GroundStationOptions o = keyed();
  o.arena = coverage::load_arena_geojson(kArena);
  o.fleet = load_fleet(kFleet);
  o.missions.auto_start = true;
  LeaseServerOptions lease;
  lease.database = dir / "semaphore.db";
  o.semaphore = lease;
  o.status_period = Duration::zero();
  return o;
}

struct Scratch {
  Scratch() {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() { std::filesystem::remove_all(dir); }
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("aerie-gs-test-" + std::to_string(::getpid()));
};

TEST(GroundStation, ComposedForALockstepRunAndKilledByDestruction) {
  Scratch scratch;
  LockstepExecutor ex(from_utime(1'760'000'000'000'000));
  InProcessBus bus(ex);
  std::vector<std::unique_ptr<TestAgent>> agents;
  for (int id = 1; id <= 3; ++id) agents.push_back(std::make_unique<TestAgent>(bus, ex, id));
  int heartbeats = 0, health = 0;
  std::vector<aerie_msgs::rtcm_t> lcm;
  auto hb_sub = subscribe<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat), [&](const aerie_msgs::heartbeat_t& hb, auto) {
        if (hb.role == aerie_msgs::heartbeat_t::ROLE_GROUND_STATION) ++heartbeats;
      });
  auto health_sub = subscribe<aerie_msgs::rtcm_relay_health_t>(
      bus, std::string(channels::kRtcmHealth),
      [&](const aerie_msgs::rtcm_relay_health_t&, auto) { ++health; });
  auto rtcm_sub =
      subscribe<aerie_msgs::rtcm_t>(bus, std::string(channels::kRtcm),
                                    [&](const aerie_msgs::rtcm_t& m, auto) { lcm.push_back(m); });

  GroundStationOptions o = simulated(scratch.dir);
  int datagrams = 0;
  o.rtcm_feed = RtcmFeedOptions{RtcmRelayCoreOptions{"sim-base"},
                                [&](std::span<const std::uint8_t>) { return ++datagrams > 0; }};
  std::uint64_t hooked = 0;
  o.on_event = [&](const Event&) { ++hooked; };
  auto gs = std::make_unique<GroundStation>(bus, ex, nullptr, std::move(o));
  ASSERT_NE(gs->missions(), nullptr);
  ASSERT_NE(gs->lease_server(), nullptr);
  ASSERT_NE(gs->rtcm_core(), nullptr);
  EXPECT_EQ(gs->rtcm_relay(), nullptr);
  EXPECT_EQ(&gs->registry(), &gs->missions()->registry());
  ASSERT_TRUE(gs->missions()->initial_plan().has_value());  // planned at construction

  const std::vector<std::uint8_t> payload = {0x3e, 0xd0, 0x00, 0x01, 0x02};  // type 1005
  const std::vector<std::uint8_t> frame = rtcm3::build_frame(payload);
  gs->feed_rtcm(frame);
  ex.run_for(5s);
  ASSERT_EQ(lcm.size(), 1u);
  EXPECT_EQ(std::vector<std::uint8_t>(lcm[0].frame.begin(), lcm[0].frame.end()), frame);
  EXPECT_EQ(datagrams, 1);
  EXPECT_GE(health, 4);
  EXPECT_EQ(gs->rtcm_health()->source.url, "sim-base");
  for (const auto& [id, t] : gs->missions()->missions()) EXPECT_TRUE(t.mission_acked) << id;
  ASSERT_TRUE(gs->missions()->auto_started_at().has_value());
  for (const auto& a : agents) EXPECT_EQ(a->kinds, std::vector<std::int8_t>{command_kind_t::START});
  gs->view().rebuild();
  EXPECT_EQ(gs->view().snapshot()->totals.up, 3);
  EXPECT_EQ(gs->view().snapshot()->totals.missions_acked, 3);
  EXPECT_EQ(hooked, gs->events().total());
  EXPECT_GE(heartbeats, 4);

  gs.reset();  // the process dies
  const int heartbeats_then = heartbeats, health_then = health;
  const int missions_then = agents[0]->missions_received;
  ex.run_for(5s);
  EXPECT_EQ(heartbeats, heartbeats_then);
  EXPECT_EQ(health, health_then);
  EXPECT_EQ(agents[0]->missions_received, missions_then);
  EXPECT_TRUE(std::filesystem::exists(scratch.dir / "semaphore.db"));
}

TEST(GroundStation, WithoutAnArenaTheViewFollowsTheFleetAlone) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  GroundStationOptions o = keyed();
  o.status_period = std::chrono::seconds(1);
  GroundStation gs(bus, ex, nullptr, std::move(o));
  EXPECT_EQ(gs.missions(), nullptr);
  EXPECT_EQ(gs.lease_server(), nullptr);
  EXPECT_FALSE(gs.rtcm_health().has_value());
  TestAgent a(bus, ex, 3);
  ex.run_for(2s);
  EXPECT_EQ(gs.registry().link(3), LinkState::kUp);
  gs.view().rebuild();
  ASSERT_NE(gs.view().snapshot()->mav(3), nullptr);
  EXPECT_EQ(gs.view().snapshot()->mav(3)->link, LinkState::kUp);
}

TEST(GroundStation, InconsistentOptionsAreRefused) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  const auto refused = [&](GroundStationOptions o) {
    try {
      GroundStation gs(bus, ex, nullptr, std::move(o));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  GroundStationOptions arena_only = keyed();
  arena_only.arena = coverage::load_arena_geojson(kArena);
  EXPECT_NE(refused(arena_only).find("go together"), std::string::npos);
  GroundStationOptions unsigned_gs;
  unsigned_gs.roster = roster();
  EXPECT_NE(refused(unsigned_gs).find("no private key"), std::string::npos);
  GroundStationOptions wrong_key = keyed();
  wrong_key.key = simulation_key(1);
  EXPECT_NE(refused(wrong_key).find("not the ground_station's key"), std::string::npos);
  GroundStationOptions unknown_agents = keyed();
  unknown_agents.roster = simulation_roster({1, 2});
  unknown_agents.arena = coverage::load_arena_geojson(kArena);
  unknown_agents.fleet = load_fleet(kFleet);
  EXPECT_NE(refused(unknown_agents).find("agent 3 of the fleet has no agent entry"),
            std::string::npos);
  GroundStationOptions source_in_lockstep = keyed();
  source_in_lockstep.rtcm_source = RtcmRelayOptions{};
  EXPECT_NE(refused(source_in_lockstep).find("real-time executor"), std::string::npos);
  GroundStationOptions both = keyed();
  both.rtcm_source = RtcmRelayOptions{};
  both.rtcm_feed = RtcmFeedOptions{};
  EXPECT_NE(refused(both).find("one RTCM input"), std::string::npos);
}

}  // namespace
}  // namespace aerie::mission_test
