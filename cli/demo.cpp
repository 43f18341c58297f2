#include "cli/demo.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "aerie_msgs/mission_state_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/config.hpp"
#include "sim/mission/lockstep_mission.hpp"
#include "sim/scenario.hpp"

namespace aerie::cli {

namespace {

using namespace std::chrono_literals;

std::filesystem::path resolve(const DemoOptions& o, const std::filesystem::path& given,
                              const char* fallback) {
  return given.empty() ? o.source_dir / fallback : given;
}

// Writes `text` to `file` through a temporary file renamed over it: never half-written.
void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

struct Outcome {
  sim::MissionScore score;
  double sim_time_s = 0;
  double wall_time_s = 0;
  int collisions = 0;
  int crashes = 0;
  bool all_landed = false;
  double planned_makespan_s = 0;
  std::optional<double> killed_at_s;
};

nlohmann::json summary_json(const DemoOptions& o, std::uint64_t seed, const Outcome& r) {
  nlohmann::json j;
  j["mode"] = o.lockstep ? "lockstep" : "multi-process";
  j["seed"] = seed;
  j["agents_requested"] = o.agents;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["coverage_ratio"] = r.score.coverage_ratio;
  j["min_separation_m"] = r.score.min_separation_m;
  j["collisions"] = r.collisions;
  j["crashes"] = r.crashes;
  j["exploration_makespan_s"] = r.score.exploration_makespan_s;
  j["planned_makespan_s"] = r.planned_makespan_s;
  j["all_landed"] = r.all_landed;
  j["ground_station_killed_at_s"] =
      r.killed_at_s ? nlohmann::json(*r.killed_at_s) : nlohmann::json(nullptr);
  nlohmann::json agents = nlohmann::json::array();
  for (const sim::AgentScore& a : r.score.agents) {
    agents.push_back({{"id", a.id},
                      {"distance_m", a.distance_m},
                      {"final_state", a.final_state},
                      {"rtk_fix_fraction", a.rtk_fix_fraction},
                      {"position_rmse_m", a.position_rmse_m}});
  }
  j["agents"] = agents;
  return j;
}

void print_summary(const Outcome& r) {
  fmt::print(
      "summary: simulated {:.1f} s in {:.1f} s wall ({:.0f}x); coverage {:.3f}; exploration "
      "makespan {:.1f} s (planned {:.1f} s); min separation {:.2f} m; collisions {}; crashes {}\n",
      r.sim_time_s, r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0,
      r.score.coverage_ratio, r.score.exploration_makespan_s, r.planned_makespan_s,
      r.score.min_separation_m, r.collisions, r.crashes);
  for (const sim::AgentScore& a : r.score.agents)
    fmt::print("  agent {}: {:<8} flew {:6.1f} m, RTK fixed {:5.1f} %, position RMSE {:.3f} m\n",
               a.id, a.final_state, a.distance_m, 100 * a.rtk_fix_fraction, a.position_rmse_m);
}

int run_lockstep(const DemoOptions& o, sim::Scenario scenario, coverage::Arena arena,
                 FleetConfig fleet) {
  std::filesystem::create_directories(o.out);
  const auto wall_start = std::chrono::steady_clock::now();
  sim::LockstepMissionOptions mo;
  const std::filesystem::path lease_db = o.out / "semaphore.db";
  std::filesystem::remove(lease_db);
  mo.semaphore_db = lease_db;
  std::unique_ptr<Recorder> recorder;
  mo.on_gs_event = [&recorder](const aerie::Event& e) {
    if (recorder) recorder->record_event(e.at, e.agent, name_of(e.level), e.text);
  };
  sim::LockstepMission mission(std::move(scenario), mo);
  const std::filesystem::path flight_db = o.out / "flight.db";
  for (const char* suffix : {"", "-wal", "-shm"})
    std::filesystem::remove(flight_db.string() + suffix);
  RecorderOptions ro;
  ro.database = flight_db;
  ro.flight_name = "demo";
  ro.notes = fmt::format("aerie demo --lockstep, {} agents, seed {}", o.agents,
                         mission.world().scenario().seed);
  ro.checkpoint_pages = 0;  // no background thread: the lockstep run stays deterministic
  recorder = std::make_unique<Recorder>(mission.bus(), mission.executor(), ro);
  mission.start_ground_station(std::move(arena), std::move(fleet));

  Outcome r;
  r.planned_makespan_s = mission.plan() ? mission.plan()->makespan_s : 0;
  const Time t0 = mission.executor().now();
  const Time end = t0 + from_seconds(o.duration_s);
  Time next_progress = t0;
  while (mission.executor().now() < end) {
    const Time now = mission.executor().now();
    if (o.kill_gs_at_s && !r.killed_at_s && mission.started_at() &&
        now >= *mission.started_at() + from_seconds(*o.kill_gs_at_s)) {
      mission.kill_ground_station();
      r.killed_at_s = to_seconds(now - t0);
      fmt::print("t={:6.1f} s  ground station killed\n", *r.killed_at_s);
    }
    if (now >= next_progress) {
      std::string line = fmt::format("t={:6.1f} s ", to_seconds(now - t0));
      for (int id : mission.agent_ids()) {
        AgentNode& a = mission.agent(id);
        line += fmt::format(" {}:{} {}/{}", id, mission::state_name(a.state()),
                            a.navigator().waypoint_index(), a.navigator().waypoint_count());
      }
      fmt::print("{}{}\n", line, mission.ground_station_running() ? "" : "  (no ground station)");
      std::fflush(stdout);
      next_progress += 30s;
    }
    if (mission.run_until_landed(std::min<Duration>(1s, end - now))) {
      r.all_landed = true;
      break;
    }
  }
  recorder.reset();
  r.sim_time_s = to_seconds(mission.executor().now() - t0);
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.score = mission.score();
  r.collisions = mission.count_events("collision");
  r.crashes = mission.count_events("crash");
  {
    std::ostringstream events;
    mission.world().write_log(events);
    write_atomically(o.out / "events.log", events.str());
  }
  write_atomically(o.out / "summary.json",
                   summary_json(o, mission.world().scenario().seed, r).dump(2) + "\n");
  print_summary(r);
  fmt::print("wrote {}\n", (o.out / "summary.json").string());
  return r.all_landed && r.collisions == 0 && r.crashes == 0 ? 0 : 1;
}

}  // namespace

int run_demo(const DemoOptions& o) {
  sim::Scenario scenario;
  coverage::Arena arena;
  FleetConfig fleet;
  try {
    scenario = sim::Scenario::load(resolve(o, o.scenario, "deploy/scenarios/ch3.yaml"));
    arena = coverage::load_arena(resolve(o, o.arena, "deploy/arenas/mbzirc_ch3.yaml"));
    fleet = load_fleet(resolve(o, o.fleet, "deploy/fleets/mbzirc3.yaml"));
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie demo: {}\n", e.what());
    return 2;
  }
  const int have = static_cast<int>(std::min(scenario.mavs.size(), fleet.agents.size()));
  if (o.agents < 1 || o.agents > have) {
    fmt::print(stderr, "aerie demo: --agents {} is not in 1..{} (MAVs in the scenario and fleet)\n",
               o.agents, have);
    return 2;
  }
  if (!(o.duration_s > 0) || (o.kill_gs_at_s && !(*o.kill_gs_at_s >= 0)) || !(o.rate > 0)) {
    fmt::print(stderr, "aerie demo: --duration and --rate must be positive, --kill-gs-at >= 0\n");
    return 2;
  }
  scenario.mavs.resize(static_cast<std::size_t>(o.agents));
  fleet.agents.resize(static_cast<std::size_t>(o.agents));
  if (o.seed) scenario.seed = *o.seed;
  spdlog::set_level(spdlog::level::warn);
  try {
    if (o.lockstep) return run_lockstep(o, std::move(scenario), std::move(arena), std::move(fleet));
    fmt::print(stderr, "aerie demo: the multi-process mode is not built yet; use --lockstep\n");
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie demo: {}\n", e.what());
    return 2;
  }
}

}  // namespace aerie::cli
