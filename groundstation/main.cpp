// aerie-gs: the ground station daemon.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/mission_manager.hpp"
#include "groundstation/recorder.hpp"
#include "groundstation/rtcm_relay.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/node_process.hpp"
#include "protocol/signing.hpp"
#include "semaphore/lease_server.hpp"

namespace {

// The nodes of one ground station process, in construction order.
struct GroundStation {
  GroundStation(aerie::Bus& bus, aerie::Executor& ex)
      : heartbeat(bus, ex, aerie_msgs::header_t::GROUND_STATION,
                  aerie_msgs::heartbeat_t::ROLE_GROUND_STATION) {}
  aerie::HeartbeatNode heartbeat;
  std::optional<aerie::Signer> signer;
  std::optional<aerie::Verifier> verifier;
  std::optional<aerie::LeaseServer> semaphore;
  std::unique_ptr<aerie::RtcmRelay> rtcm;
  std::unique_ptr<aerie::RtcmHealthPublisher> rtcm_health;
  aerie::EventLog events;
  std::unique_ptr<aerie::MissionManager> missions;
  std::unique_ptr<aerie::FleetView> view;
  aerie::TimerHandle status_log;
  std::unique_ptr<aerie::Recorder> recorder;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aerie-gs: the ground station daemon (missions, fleet status, semaphore, RTK relay)"};
  aerie::NodeProcessOptions options;
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]");

  std::filesystem::path key_file;
  aerie::LeaseServerOptions semaphore;
  double lease_s = aerie::to_seconds(semaphore.lease);
  app.add_option("--keys", key_file,
                 "signing key file (aerie keygen); the ground station signs with key 1000 if the "
                 "file has it, else with its first key");
  app.add_option("--semaphore-db", semaphore.database,
                 "SQLite file of the drop-box semaphore; runs the semaphore server (needs --keys)");
  app.add_option("--lease", lease_s, "drop-box lease lifetime [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  std::string rtcm_source;
  aerie::RtcmRelayOptions rtcm;
  double stall_s = aerie::to_seconds(rtcm.stall_timeout);
  bool no_udp = false;
  app.add_option("--rtcm-source", rtcm_source,
                 "relay RTCM 3 corrections from tcp://IP:PORT, udp://[IP]:PORT, "
                 "serial://DEVICE[?baud=N] or file://PATH[?rate=BYTES_PER_S][&loop=1]");
  app.add_option("--rtcm-udp-address", rtcm.udp_address,
                 "IPv4 (broadcast) address of the RTK second link")
      ->capture_default_str();
  app.add_option("--rtcm-udp-port", rtcm.udp_port, "UDP port of the RTK second link")
      ->capture_default_str();
  app.add_flag("--rtcm-no-udp", no_udp, "send RTCM on LCM only");
  app.add_option("--rtcm-stall", stall_s, "reconnect a source silent for this long [s]")
      ->capture_default_str();
  std::filesystem::path arena_file, fleet_file;
  bool no_replan = false;
  bool auto_start = false;
  double status_period_s = 5;
  app.add_option("--arena", arena_file,
                 "arena (GeoJSON or YAML) to plan and distribute (needs --fleet)");
  app.add_option("--fleet", fleet_file, "fleet YAML: MAV ids, launch points, altitudes, camera");
  app.add_flag_callback(
         "--print-fleet-keys",
         [] {
           aerie::params::print_table(std::cout, aerie::fleet_keys());
           throw CLI::Success();
         },
         "print every key of the --fleet file (type, unit, default, range) and exit")
      ->trigger_on_parse();
  app.add_flag("--no-replan", no_replan, "do not re-plan the remainder of a lost MAV");
  app.add_flag("--auto-start", auto_start,
               "send START to the fleet once every agent acknowledged its mission and reports a "
               "healthy estimator (needs --arena); without it the operator starts the mission "
               "(aerie command --fleet start)");
  app.add_option("--status-period", status_period_s, "period of the one-line fleet status log [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bool sim_clock = false;
  app.add_flag("--sim-clock", sim_clock,
               "follow the simulator's clock (sim_clock_t) instead of the wall clock, as every "
               "process of a multi-process simulation does; RTCM I/O stays on the wall clock");
  aerie::RecorderOptions record;
  app.add_option("--record", record.database,
                 "record every AERIE_* message and ground-station event into this SQLite file "
                 "(see aerie log)");
  CLI11_PARSE(app, argc, argv);
  semaphore.lease = aerie::from_seconds(lease_s);

  // `ex` runs every node; `io` (the same executor unless --sim-clock) the relay's sockets.
  const auto setup = [&](aerie::Bus& bus, aerie::Executor& ex,
                         aerie::RealtimeExecutor& io) -> std::shared_ptr<void> {
    auto gs = std::make_shared<GroundStation>(bus, ex);
    if (!record.database.empty()) {
      record.flight_name = "aerie-gs";
      gs->recorder = std::make_unique<aerie::Recorder>(bus, ex, record);
      gs->recorder->record_event(ex.now(), aerie_msgs::header_t::GROUND_STATION, "gs_started",
                                 "aerie-gs started on " + options.bus_url);
    }
    if (arena_file.empty() != fleet_file.empty())
      throw std::runtime_error("--arena and --fleet go together");
    if (auto_start && arena_file.empty()) throw std::runtime_error("--auto-start needs --arena");
    if (!key_file.empty()) {
      std::vector<aerie::SigningKey> keys = aerie::load_keys(key_file);
      auto own = std::find_if(keys.begin(), keys.end(), [](const aerie::SigningKey& k) {
        return k.id == aerie_msgs::header_t::GROUND_STATION;
      });
      gs->signer.emplace(own != keys.end() ? *own : keys.front());
      gs->verifier.emplace(std::move(keys));
    }
    if (!semaphore.database.empty()) {
      if (!gs->signer) throw std::runtime_error("--semaphore-db needs --keys");
      gs->semaphore.emplace(bus, ex, *gs->signer, *gs->verifier, semaphore);
    }
    if (!rtcm_source.empty()) {
      rtcm.source = aerie::RtcmSource::parse(rtcm_source);
      rtcm.stall_timeout = aerie::from_seconds(stall_s);
      rtcm.udp_enabled = !no_udp;
      gs->rtcm = std::make_unique<aerie::RtcmRelay>(bus, io, rtcm);
      gs->rtcm_health = std::make_unique<aerie::RtcmHealthPublisher>(
          bus, ex, [relay = gs->rtcm.get()] { return relay->health(); });
    }
    if (!arena_file.empty()) {
      if (!gs->signer) throw std::runtime_error("--arena needs --keys");
      aerie::MissionManagerOptions mo;
      mo.replan = !no_replan;
      mo.auto_start = auto_start;
      gs->missions = std::make_unique<aerie::MissionManager>(
          bus, ex, *gs->signer, *gs->verifier, aerie::coverage::load_arena(arena_file),
          aerie::load_fleet(fleet_file), gs->events, mo);
      gs->missions->start();
    }
    aerie::FleetView::RtkHealthFn rtk_health;
    if (gs->rtcm) rtk_health = [relay = gs->rtcm.get()] { return relay->health(); };
    gs->view = std::make_unique<aerie::FleetView>(bus, ex, gs->events, gs->missions.get(),
                                                  gs->semaphore ? &*gs->semaphore : nullptr,
                                                  std::move(rtk_health));
    gs->status_log = ex.every(aerie::from_seconds(status_period_s), [view = gs->view.get()] {
      spdlog::info("{}", view->snapshot()->summary());
    });
    return gs;
  };
  if (sim_clock) {
    return aerie::run_sim_node_process(
        options, [&](aerie::Bus& bus, aerie::SimClockExecutor& ex, aerie::RealtimeExecutor& io) {
          return setup(bus, ex, io);
        });
  }
  return aerie::run_node_process(
      options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) { return setup(bus, ex, ex); });
}
