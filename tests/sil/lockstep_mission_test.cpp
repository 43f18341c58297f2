// The ground station, the simulator and three agents run a mission in lockstep with the
// correction relay and the drop-box semaphore in the loop. Each agent is given a disc on its pad
// (world state, as after a pick) at a seeded moment while it explores and delivers it with its
// own lease client. The test checks that nobody ever holds the box together with another, that
// every request is served, that the relay carried every correction on both links, and that the
// mission still completes.
#include "sil/lockstep_mission.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "semaphore/lease_client.hpp"

namespace aerie::sil {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::mission_state_t;

// Puts a small disc on agent `id`'s pad with the magnet on, at a seeded moment while it explores.
struct DiscGiver {
  DiscGiver(LockstepMission& m, int id, std::uint64_t seed) : mission(m), agent(id), rng(seed) {
    std::uniform_real_distribution<double> wait(20.0, 30.0);
    timer = mission.executor().after(from_seconds(wait(rng)), [this] { give(); });
  }
  void give() {
    sim::World& w = mission.world();
    sim::MavState* m = w.mav(agent);
    int taken = 0;
    for (std::size_t i = 0; i < w.objects().size(); ++i) {
      sim::ObjectState& o = w.objects()[i];
      if (o.kind != aerie_msgs::body_state_t::KIND_SMALL_OBJECT || o.carried_by != 0) continue;
      if (taken++ < agent - 1) continue;  // a different disc for each agent
      o.carried_by = agent;
      o.moving = false;
      o.hold_force_n = w.scenario().gripper.holding_force_n;  // latched centred, no gap
      m->carrying = static_cast<int>(i);
      m->magnet_on = true;
      return;
    }
  }
  LockstepMission& mission;
  int agent;
  std::mt19937_64 rng;
  TimerHandle timer;
};

TEST(LockstepMission, ThreeAgentsExploreLandAndTakeTurnsAtTheBox) {
  const std::filesystem::path db =
      std::filesystem::temp_directory_path() / "aerie_lockstep_mission_semaphore.db";
  std::filesystem::remove(db);
  LockstepMissionOptions o;
  o.semaphore_db = db;
  o.agent.trial.max_passes = 1;     // explore once and land
  o.agent.targets.enabled = false;  // the discs are given, not picked
  LockstepMission mission(sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml"), o);
  mission.start_ground_station(
      coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml"),
      load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml"));
  std::map<int, std::unique_ptr<DiscGiver>> givers;
  for (int id : mission.agent_ids())
    givers[id] = std::make_unique<DiscGiver>(mission, id, hal::derive_seed(1, 900, id));
  int max_holders = 0, queued = 0;
  long holding_samples = 0;
  TimerHandle watch = mission.executor().every(10ms, [&] {
    int holders = 0, waiting = 0;
    for (int id : mission.agent_ids()) {
      holders += mission.agent(id).lease().holding();
      waiting += mission.agent(id).lease().state() == LeaseState::kQueued;
    }
    max_holders = std::max(max_holders, holders);
    queued = std::max(queued, waiting);
    holding_samples += holders > 0;
  });
  ASSERT_TRUE(mission.run_until_landed(10min));
  // The relay carried the simulated base's stream on both links; each agent passed every frame
  // once to its receiver and dropped the other link's copy.
  ASSERT_NE(mission.relay(), nullptr);
  const RtcmRelayHealth relay = mission.relay()->health();
  EXPECT_GT(relay.source.frames, 200u);
  EXPECT_EQ(relay.source.crc_errors, 0u);
  EXPECT_EQ(relay.lcm.frames, relay.source.frames);
  EXPECT_EQ(relay.udp.frames, relay.source.frames);
  for (int id : mission.agent_ids()) {
    const RtcmDedupStats& d = mission.agent(id).link().rtcm_stats();
    EXPECT_EQ(d.passed, relay.source.frames) << "agent " << id;
    EXPECT_EQ(d.duplicates, relay.source.frames) << "agent " << id;
    EXPECT_EQ(mission.rig().hal(id).rtcm_stats().crc_errors, 0u) << "agent " << id;
  }
  const MissionScore score = mission.score();
  EXPECT_EQ(max_holders, 1);
  int grants = 0;
  for (int id : mission.agent_ids()) {
    EXPECT_EQ(mission.agent(id).delivered_to_box(), 1) << "agent " << id;
    EXPECT_EQ(mission.agent(id).dropped_in_zone(), 0) << "agent " << id;
    grants += mission.agent(id).delivered_to_box();
  }
  EXPECT_GT(queued, 0);  // some asked while another held the box, and waited their turn
  ASSERT_NE(mission.lease_server(), nullptr);
  EXPECT_EQ(mission.lease_server()->stats().grants, static_cast<std::uint64_t>(grants));
  EXPECT_EQ(mission.lease_server()->stats().refused, 0u);
  EXPECT_GE(score.coverage_ratio, 0.99);
  EXPECT_GE(score.min_separation_m, 2.0);
  EXPECT_EQ(mission.count_events(aerie_msgs::sim_event_kind_t::COLLISION), 0);
  EXPECT_EQ(mission.count_events(aerie_msgs::sim_event_kind_t::CRASH), 0);
  for (const AgentScore& a : score.agents) {
    EXPECT_EQ(a.final_state, "LANDED") << a.id;
    EXPECT_EQ(a.rtk_fix_fraction, 1.0) << a.id;
    EXPECT_LT(a.position_rmse_m, 0.05) << a.id;
  }
  std::printf(
      "box: %d grants, %d waits in the queue, held %.1f s of the mission; coverage %.4f, "
      "makespan %.1f s\n",
      grants, queued, static_cast<double>(holding_samples) * 0.01, score.coverage_ratio,
      score.exploration_makespan_s);
  std::filesystem::remove(db);
}

}  // namespace
}  // namespace aerie::sil
