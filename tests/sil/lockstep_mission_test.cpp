// The ground station, the simulator and three agents run a mission in lockstep with the
// correction relay and the drop-box semaphore in the loop. Until perception lands, a box client
// per agent (the real LeaseClient with that agent's key) plays the agent's part at the box: while
// its agent explores it asks for the box at seeded random moments, holds it for a few seconds
// and releases it. The test checks that nobody ever holds the box together with another, that
// every request is served, that the relay carried every correction on both links, and that the
// mission still completes.
#include "sil/lockstep_mission.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "aerie_msgs/mission_state_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "protocol/simulation_keys.hpp"
#include "semaphore/lease_client.hpp"

namespace aerie::sil {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::mission_state_t;

struct BoxPlayer {
  BoxPlayer(LockstepMission& m, int id, std::uint64_t seed)
      : mission(m),
        agent(id),
        signer(id, simulation_key(id)),
        verifier(m.roster()),
        client(m.bus(), m.executor(), id, signer, verifier),
        rng(seed) {
    client.on_state_change([this](LeaseState s) {
      if (s == LeaseState::kHolding) {
        ++grants;
        std::uniform_real_distribution<double> hold(2.0, 6.0);
        release_timer = mission.executor().after(from_seconds(hold(rng)), [this] {
          client.release();
          schedule();
        });
      }
      if (s == LeaseState::kQueued) ++queued;
      if (s == LeaseState::kUnreachable) ++unreachable;
    });
    schedule();
  }
  void schedule() {
    std::uniform_real_distribution<double> wait(5.0, 25.0);
    request_timer = mission.executor().after(from_seconds(wait(rng)), [this] {
      if (mission.agent(agent).state() == mission_state_t::EXPLORE && client.request())
        ++requests;
      else
        schedule();
    });
  }

  LockstepMission& mission;
  int agent;
  Signer signer;
  Verifier verifier;
  LeaseClient client;
  std::mt19937_64 rng;
  int requests = 0, grants = 0, queued = 0, unreachable = 0;
  TimerHandle request_timer, release_timer;
};

TEST(LockstepMission, ThreeAgentsExploreLandAndTakeTurnsAtTheBox) {
  const std::filesystem::path db =
      std::filesystem::temp_directory_path() / "aerie_lockstep_mission_semaphore.db";
  std::filesystem::remove(db);
  LockstepMissionOptions o;
  o.semaphore_db = db;
  o.agent.trial.max_passes = 1;  // explore once and land
  LockstepMission mission(sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml"), o);
  mission.start_ground_station(
      coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml"),
      load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml"));
  std::map<int, std::unique_ptr<BoxPlayer>> players;
  for (int id : mission.agent_ids())
    players[id] = std::make_unique<BoxPlayer>(mission, id, sim::derive_seed(1, 900, id));
  int max_holders = 0;
  long holding_samples = 0;
  TimerHandle watch = mission.executor().every(10ms, [&] {
    int holders = 0;
    for (auto& [id, p] : players) holders += p->client.holding();
    max_holders = std::max(max_holders, holders);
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
  int grants = 0, queued = 0;
  for (auto& [id, p] : players) {
    queued += p->queued;
    EXPECT_GE(p->requests, 2) << "agent " << id;
    EXPECT_EQ(p->unreachable, 0) << "agent " << id;
    // Every request was granted, except one still waiting when its agent left EXPLORE.
    EXPECT_GE(p->grants, p->requests - 1) << "agent " << id;
    grants += p->grants;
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
