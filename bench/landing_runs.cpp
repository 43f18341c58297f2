// Challenge 1 figures: N seeded lockstep landings (sil::LockstepMission: the ground station's
// mission, the real agent, the simulator's physics) on deploy/scenarios/ch1.yaml with its wind
// and sensor noise, the platform at one speed, the track at the scenario's pose or another;
// prints each run and the distribution (success rate, start-to-stop median and quartiles,
// unsafe descents, crashes, aborts, touchdown offset and relative speed).
//
//   landing_runs [--runs 20] [--first-seed 1] [--speed-kmh 15] [--centre X Y --heading DEG]
//                [--limit-s 120] [--timeline]
//
// --timeline prints each run's milestones in seconds after arming: take-off done, first
// detection, FOLLOW, LAND, motors off (the run is stepped 20 ms at a time to watch them).
//
// Success: landed on the deck (motors off there), no crash, no unsafe descent. A run that does
// not land within --limit-s simulated seconds fails.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <vector>

#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "sil/lockstep_mission.hpp"

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aerie;
  CLI::App app("seeded lockstep Challenge 1 landings and their distribution");
  int runs = 20;
  std::uint64_t first_seed = 1;
  double speed_kmh = 15, limit_s = 120;
  std::vector<double> centre;
  std::optional<double> heading;
  app.add_option("--runs", runs)->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", first_seed);
  app.add_option("--speed-kmh", speed_kmh)->check(CLI::Range(0.0, 40.0));
  app.add_option("--centre", centre)->expected(2);
  app.add_option("--heading", heading)->check(CLI::Range(-360.0, 360.0));
  app.add_option("--limit-s", limit_s)->check(CLI::PositiveNumber);
  bool timeline = false;
  app.add_flag("--timeline", timeline);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::err);

  int ok = 0, unsafe = 0, crashes = 0, aborts = 0;
  std::vector<double> times, offsets, rel_speeds;
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(i);
    sim::Scenario scenario = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch1.yaml");
    scenario.seed = seed;
    scenario.platform.schedule = {{1e9, speed_kmh / 3.6}};
    coverage::Arena arena = coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch1.yaml");
    FleetConfig fleet = load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc1.yaml");
    if (centre.size() == 2) scenario.platform.centre_m = {centre[0], centre[1]};
    if (heading) scenario.platform.heading_deg = *heading;
    fleet.platform_track = PlatformTrack{scenario.platform.centre_m, scenario.platform.heading_deg};
    const auto wall = std::chrono::steady_clock::now();
    sil::LockstepMission mission(std::move(scenario));
    mission.start_ground_station(std::move(arena), std::move(fleet));
    if (!timeline) {
      mission.run_until_landed(from_seconds(limit_s));
    } else {
      // Milestones [s] after arming: take-off done, first detection, FOLLOW, LAND, motors off.
      std::optional<double> armed, explore, seen, follow, land, off;
      const auto since = [&](const std::optional<double>& t) {
        return t && armed ? fmt::format("{:5.1f}", *t - *armed) : std::string("    -");
      };
      const Time end = mission.executor().now() + from_seconds(limit_s);
      bool done = false;
      while (!done && mission.executor().now() < end) {
        done = mission.run_until_landed(std::chrono::milliseconds(20));
        const double t = to_seconds(mission.executor().now().time_since_epoch());
        const sim::MavState& m = mission.world().mavs().front();
        AgentNode& a = mission.agent(1);
        const landing::PlatformLanding& pl = a.platform_landing();
        if (!armed && m.armed) armed = t;
        if (!explore && a.state() == aerie_msgs::mission_state_t::EXPLORE) explore = t;
        if (!seen && pl.detections() > 0) seen = t;
        if (!follow && pl.state() == landing::LandingState::kFollow) follow = t;
        if (!land && pl.state() == landing::LandingState::kLand) land = t;
        if (!off && armed && !m.armed) off = t;
      }
      fmt::print(
          "seed {:3} timeline: take-off done {}  first detection {}  FOLLOW {}  LAND {}  "
          "motors off {}\n",
          seed, since(explore), since(seen), since(follow), since(land), since(off));
    }
    const sil::LandingScore s = mission.landing_score();
    const int a = mission.agent(1).platform_landing().aborts();
    const bool success = s.landed && s.crashes == 0 && s.unsafe_descents == 0;
    ok += success ? 1 : 0;
    unsafe += s.unsafe_descents;
    crashes += s.crashes;
    aborts += a;
    if (success) times.push_back(*s.landing_time_s);
    if (s.touchdown_offset_m) offsets.push_back(*s.touchdown_offset_m);
    if (s.touchdown_rel_speed_mps) rel_speeds.push_back(*s.touchdown_rel_speed_mps);
    fmt::print(
        "seed {:3}: {:<10} start-to-stop {:6} s  offset {:5} m  rel speed {:5} m/s  aborts {}  "
        "unsafe {}  crashes {}  task {}  ({:.0f} s wall)\n",
        seed, success ? "landed" : "FAILED",
        s.landing_time_s ? fmt::format("{:.1f}", *s.landing_time_s) : "-",
        s.touchdown_offset_m ? fmt::format("{:.2f}", *s.touchdown_offset_m) : "-",
        s.touchdown_rel_speed_mps ? fmt::format("{:.2f}", *s.touchdown_rel_speed_mps) : "-", a,
        s.unsafe_descents, s.crashes, name_of(mission.agent(1).platform_landing().state()),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count());
    std::fflush(stdout);
  }
  fmt::print(
      "\n{} runs at {:.0f} km/h: success {}/{} ({:.0f} %); start-to-stop median {:.1f} s "
      "(quartiles {:.1f} / {:.1f}, max {:.1f}); unsafe descents {}; crashes {}; aborts {}; "
      "touchdown offset median {:.2f} m (max {:.2f}); relative speed median {:.2f} m/s (max "
      "{:.2f})\n",
      runs, speed_kmh, ok, runs, 100.0 * ok / runs, quantile(times, 0.5), quantile(times, 0.25),
      quantile(times, 0.75), quantile(times, 1), unsafe, crashes, aborts, quantile(offsets, 0.5),
      quantile(offsets, 1), quantile(rel_speeds, 0.5), quantile(rel_speeds, 1));
  return 0;
}
