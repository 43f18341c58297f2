// aerie-sim: the software-in-the-loop world in real time. Runs the world of a scenario on the
// real-time executor at a speed factor, publishes sim_clock_t and sim_ground_truth_t over LCM,
// serves the simulated base receiver's RTCM 3 stream on a TCP port of 127.0.0.1, and announces
// itself with heartbeats. (Lockstep runs put World, SimHal and the agents in one process.)
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <fstream>
#include <memory>
#include <optional>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/node_process.hpp"
#include "sim/rtcm_base.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace {

struct SimProcess {
  SimProcess(aerie::sim::Scenario scenario, aerie::Bus& bus, aerie::RealtimeExecutor& ex,
             double rate, int rtcm_port, std::string event_log)
      : world(std::move(scenario)),
        heartbeat(bus, ex, aerie_msgs::header_t::SIMULATOR,
                  aerie_msgs::heartbeat_t::ROLE_SIMULATOR),
        publisher(world, bus, ex, rate),
        base(world.scenario().base.position, world.scenario().base.station_id,
             world.scenario().base.arp_period_s / rate,
             world.scenario().base.observation_period_s / rate,
             aerie::sim::derive_seed(world.scenario().seed, 50)),
        log_path(std::move(event_log)) {
    world.on_event = [](const aerie::sim::Event& e) {
      spdlog::info("sim t={:.3f} {} body {} other {} value {:.3f} {}", e.t_s, e.kind, e.body,
                   e.other, e.value, e.detail);
    };
    world.start(ex, rate);
    if (rtcm_port >= 0) {
      server.emplace(ex.io_context(), static_cast<std::uint16_t>(rtcm_port));
      spdlog::info("aerie-sim: RTCM 3 base stream on tcp://127.0.0.1:{}", server->port());
      base.on_frame([this](std::span<const std::uint8_t> f) { server->send(f); });
    }
    base.start(ex);
    spdlog::info("aerie-sim: scenario '{}', seed {}, {} MAVs, {} objects, rate {}x",
                 world.scenario().name, world.scenario().seed, world.mavs().size(),
                 world.objects().size(), rate);
  }
  ~SimProcess() {
    spdlog::info("aerie-sim: simulated {:.2f} s, {} events, {} RTCM frames ({} bytes)",
                 world.time_s(), world.events().size(), base.frames_sent(), base.bytes_sent());
    if (log_path.empty()) return;
    std::ofstream out(log_path);
    world.write_log(out);
  }

  aerie::sim::World world;
  aerie::HeartbeatNode heartbeat;
  aerie::sim::WorldPublisher publisher;
  aerie::sim::RtcmBase base;
  std::optional<aerie::sim::RtcmTcpServer> server;
  std::string log_path;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aerie-sim: the software-in-the-loop world of MAVs, objects and platform"};
  aerie::NodeProcessOptions options;
  std::string scenario_file;
  std::optional<std::int64_t> seed;
  double rate = 1.0;
  int rtcm_port = 7701;
  std::string event_log;
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]");
  app.add_option("--scenario", scenario_file, "scenario YAML (deploy/scenarios/ch3.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "override the scenario's seed");
  app.add_option("--rate", rate, "speed factor: simulated seconds per wall second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--rtcm-port", rtcm_port,
                 "TCP port on 127.0.0.1 for the base's RTCM 3 stream (0: any free, -1: off)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 65535));
  app.add_option("--event-log", event_log, "write the event log (crashes, pickups, ...) here");
  CLI11_PARSE(app, argc, argv);
  return aerie::run_node_process(options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) {
    aerie::sim::Scenario s =
        scenario_file.empty() ? aerie::sim::Scenario{} : aerie::sim::Scenario::load(scenario_file);
    if (seed) s.seed = static_cast<std::uint64_t>(*seed);
    return std::make_shared<SimProcess>(std::move(s), bus, ex, rate, rtcm_port, event_log);
  });
}
