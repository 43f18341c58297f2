// Ground-station cost of fleet traffic: 100 MAVs, each sending odometry_t at 5 Hz, agent_status_t
// at 1 Hz and heartbeat_t at 1 Hz, into the mission manager (its fleet registry: link tracking,
// lost-agent check) and the fleet view (a snapshot rebuilt at 5 Hz) on one InProcessBus and
// lockstep executor. One iteration is one simulated second of traffic; its CPU time is the ground
// station's cost per second: the target is below 0.25 s (a quarter of one core). The message
// bytes are encoded outside the timed part (the agents' cost, not the ground station's); bus
// delivery, decoding and every reaction are inside it. Missions are not re-sent (steady state:
// all acked), since the planner plans at most 16 agents.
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

namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

aerie::SigningKey key_for(std::int32_t id) {
  return aerie::SigningKey{id, std::vector<std::uint8_t>(32, static_cast<std::uint8_t>(id + 1))};
}

void BM_FleetTrafficSecond(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  const int n = static_cast<int>(state.range(0));
  aerie::LockstepExecutor ex(aerie::Time{} + 1'700'000'000s);
  aerie::InProcessBus bus(ex);
  aerie::Signer signer(key_for(aerie_msgs::header_t::GROUND_STATION));
  aerie::Verifier verifier({key_for(aerie_msgs::header_t::GROUND_STATION)});
  aerie::EventLog log;
  aerie::FleetConfig fleet;
  for (int id = 1; id <= n; ++id) fleet.agents.push_back(aerie::FleetAgent{id, 5.0, {}, {}});
  aerie::MissionManager manager(
      bus, ex, signer, verifier,
      aerie::coverage::load_arena_geojson(std::string(AERIE_SOURCE_DIR) +
                                          "/deploy/arenas/mbzirc_ch3.geojson"),
      fleet, log);
  aerie::FleetView view(bus, ex, log, &manager);

  std::vector<Bytes> odometry, status, heartbeat;
  for (int id = 1; id <= n; ++id) {
    aerie_msgs::odometry_t o{};
    o.header.sender = o.agent_id = id;
    o.position = {double(id), 2.0 * id, 5};
    o.orientation[0] = 1;
    odometry.push_back(aerie::encode(o));
    aerie_msgs::agent_status_t s{};
    s.header.sender = s.agent_id = id;
    s.mission_state.value = aerie_msgs::mission_state_t::EXPLORE;
    s.waypoint_index = 3;
    s.waypoint_count = 40;
    status.push_back(aerie::encode(s));
    aerie_msgs::heartbeat_t hb{};
    hb.header.sender = id;
    hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
    heartbeat.push_back(aerie::encode(hb));
  }
  std::uint64_t messages = 0;
  for (auto _ : state) {
    for (int slot = 0; slot < 5; ++slot) {  // 200 ms each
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
  aerie::FleetView view(bus, ex, log);
  for (int id = 1; id <= 100; ++id) {
    aerie_msgs::agent_status_t s{};
    s.header.sender = s.agent_id = id;
    bus.publish(aerie::channels::kAgentStatus, aerie::encode(s));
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
