// Ground-station cost of fleet traffic: 100 MAVs, each sending odometry_t at 5 Hz, agent_status_t
// at 1 Hz and heartbeat_t at 1 Hz, into the mission manager (its fleet registry: link tracking,
// lost-agent check) and the fleet view (a snapshot rebuilt at 5 Hz) on one InProcessBus and
// lockstep executor. One iteration is one simulated second of traffic; its CPU time is the ground
// station's cost per second: the target is below 0.25 s (a quarter of one core). The message
// bytes are encoded and signed outside the timed part (the agents' cost, not the ground
// station's); bus delivery, decoding, signature verification and every reaction are inside it.
// Missions are not re-sent (steady state: all acked), since the planner plans at most 16 agents.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/mission_manager.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"

namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

// The roster of agents 1..n with their simulation keys.
aerie::Roster roster_of(int n) {
  std::vector<std::int32_t> ids;
  for (int id = 1; id <= n; ++id) ids.push_back(id);
  return aerie::simulation_roster(ids);
}

// Stamped and signed as agent `id` sends it.
template <class T>
Bytes signed_bytes(T m, const aerie::Signer& signer, aerie::Time at) {
  m.header.utime = aerie::to_utime(at);
  m.header.sender = signer.node_id();
  m.header.seq = signer.next_seq<T>();
  signer.sign(m);
  return aerie::encode(m);
}

void BM_FleetTrafficSecond(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  const int n = static_cast<int>(state.range(0));
  aerie::LockstepExecutor ex(aerie::Time{} + 1'700'000'000s);
  aerie::InProcessBus bus(ex);
  aerie::Signer signer(aerie_msgs::header_t::GROUND_STATION,
                       aerie::simulation_key(aerie_msgs::header_t::GROUND_STATION));
  aerie::Verifier verifier(roster_of(n));
  std::vector<aerie::Signer> agents;
  for (int id = 1; id <= n; ++id) agents.emplace_back(id, aerie::simulation_key(id));
  aerie::EventLog log;
  aerie::FleetConfig fleet;
  for (int id = 1; id <= n; ++id) fleet.agents.push_back(aerie::FleetAgent{id, 5.0, {}, {}});
  aerie::MissionManager manager(
      bus, ex, signer, verifier,
      aerie::coverage::load_arena_geojson(std::string(AERIE_SOURCE_DIR) +
                                          "/deploy/arenas/mbzirc_ch3.geojson"),
      fleet, log);
  aerie::FleetView view(bus, ex, log, verifier, &manager);

  // Each slot's messages are signed by the agents with the timing paused: the ground station
  // verifies, it does not sign them.
  std::vector<Bytes> odometry, status, heartbeat;
  const auto make_slot = [&] {
    odometry.clear();
    status.clear();
    heartbeat.clear();
    for (int id = 1; id <= n; ++id) {
      const aerie::Signer& a = agents[static_cast<std::size_t>(id - 1)];
      aerie_msgs::odometry_t o{};
      o.agent_id = id;
      o.position = {double(id), 2.0 * id, 5};
      o.orientation[0] = 1;
      odometry.push_back(signed_bytes(o, a, ex.now()));
      aerie_msgs::agent_status_t s{};
      s.agent_id = id;
      s.mission_state.value = aerie_msgs::mission_state_t::EXPLORE;
      s.waypoint_index = 3;
      s.waypoint_count = 40;
      status.push_back(signed_bytes(s, a, ex.now()));
      aerie_msgs::heartbeat_t hb{};
      hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
      heartbeat.push_back(signed_bytes(hb, a, ex.now()));
    }
  };
  std::uint64_t messages = 0;
  for (auto _ : state) {
    for (int slot = 0; slot < 5; ++slot) {  // 200 ms each
      state.PauseTiming();
      make_slot();
      state.ResumeTiming();
      for (int i = 0; i < n; ++i) {
        bus.publish(aerie::channels::kOdometry, odometry[static_cast<std::size_t>(i)]);
        if (i % 5 == slot) {
          bus.publish(aerie::channels::kAgentStatus, status[static_cast<std::size_t>(i)]);
          bus.publish(aerie::channels::kHeartbeat, heartbeat[static_cast<std::size_t>(i)]);
          messages += 2;
        }
        ++messages;
      }
      ex.run_for(200ms);
    }
  }
  if (view.snapshot()->totals.up != n) state.SkipWithError("not every MAV is up");
  state.counters["messages_per_s_of_traffic"] =
      benchmark::Counter(static_cast<double>(messages) / static_cast<double>(state.iterations()));
  state.counters["msgs"] =
      benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FleetTrafficSecond)->Arg(100)->Unit(benchmark::kMillisecond);

// Reading the snapshot, as a UI thread does.
void BM_SnapshotRebuild(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  aerie::LockstepExecutor ex(aerie::Time{} + 1'700'000'000s);
  aerie::InProcessBus bus(ex);
  aerie::EventLog log;
  aerie::Verifier verifier(roster_of(100));
  aerie::FleetView view(bus, ex, log, verifier);
  for (int id = 1; id <= 100; ++id) {
    aerie_msgs::agent_status_t s{};
    s.agent_id = id;
    bus.publish(aerie::channels::kAgentStatus,
                signed_bytes(s, aerie::Signer(id, aerie::simulation_key(id)), ex.now()));
  }
  ex.run_for(1ms);
  for (auto _ : state) {
    view.rebuild();
    benchmark::DoNotOptimize(view.snapshot());
  }
}
BENCHMARK(BM_SnapshotRebuild)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
