// aerie-gs: the ground station daemon: its options, then the GroundStation composition and its
// web dashboard.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "aerie_msgs/header_t.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/ground_station.hpp"
#include "groundstation/recorder.hpp"
#include "groundstation/rtcm_relay.hpp"
#include "protocol/command_line.hpp"
#include "protocol/exit_codes.hpp"
#include "protocol/input_error.hpp"
#include "protocol/node_key.hpp"
#include "protocol/node_process.hpp"
#include "protocol/roster.hpp"
#include "semaphore/lease_server.hpp"
#include "web/access_token.hpp"
#include "web/dashboard.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "aerie-gs: the ground station daemon (missions, fleet status, semaphore, RTK relay)"};
  aerie::NodeProcessOptions options;
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]")
      ->check(aerie::kFinitePositive);

  std::filesystem::path key_file;
  aerie::LeaseServerOptions semaphore;
  double lease_s = aerie::to_seconds(semaphore.lease);
  app.add_option("--key", key_file,
                 "the ground station's private key file (aerie keygen --role ground_station; mode "
                 "0600): it signs everything it sends with it")
      ->required();
  app.add_option("--semaphore-db", semaphore.database,
                 "SQLite file of the drop-box semaphore; runs the semaphore server");
  app.add_option("--lease", lease_s, "drop-box lease lifetime [s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();

  std::string rtcm_source;
  aerie::RtcmRelayOptions rtcm;
  double stall_s = aerie::to_seconds(rtcm.stall_timeout);
  bool no_udp = false;
  app.add_option("--rtcm-source", rtcm_source,
                 "relay RTCM 3 corrections from tcp://IP:PORT, udp://[IP]:PORT, "
                 "serial://DEVICE[?baud=N], file://PATH[?rate=BYTES_PER_S][&loop=1] or "
                 "ntrip://[USER[:PASSWORD]@]HOST:PORT/MOUNT[?version=1][&gga=LAT,LON,HEIGHT]");
  std::string rtcm_serve;
  app.add_option("--rtcm-serve", rtcm_serve,
                 "also serve the relayed corrections as an NTRIP caster: "
                 "ntrip://[USER:PASSWORD@][IP]:PORT/MOUNT, e.g. ntrip://:2101/AERIE (needs "
                 "--rtcm-source)");
  app.add_option("--rtcm-udp-address", rtcm.udp_address,
                 "IPv4 (broadcast) address of the RTK second link")
      ->capture_default_str();
  app.add_option("--rtcm-udp-port", rtcm.udp_port, "UDP port of the RTK second link")
      ->capture_default_str();
  app.add_flag("--rtcm-no-udp", no_udp, "send RTCM on LCM only");
  app.add_option("--rtcm-stall", stall_s, "reconnect a source silent for this long [s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  std::filesystem::path arena_file, fleet_file;
  bool no_replan = false;
  bool auto_start = false;
  double status_period_s = 5;
  app.add_option("--arena", arena_file,
                 "arena (GeoJSON or YAML) to plan and distribute (needs --fleet)");
  app.add_option("--fleet", fleet_file,
                 "fleet YAML: the nodes (public keys and roles) every message is verified "
                 "against; with --arena also the MAV ids, launch points, altitudes, camera")
      ->required();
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
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  bool sim_clock = false;
  app.add_flag(
      "--sim-clock", sim_clock,
      "follow the simulator's clock (sim_clock_t) instead of the wall clock, as every "
      "process of a multi-process simulation does; RTCM I/O stays on the wall clock; "
      "the simulator's drop box sensing (objects landing in the box or the zone) then counts "
      "the score");
  aerie::RecorderOptions record;
  app.add_option("--record", record.database,
                 "record every AERIE_* message and ground-station event into this SQLite file "
                 "(see aerie log)");
  std::string http = "127.0.0.1:8080";
  int http_fd = -1;
  std::filesystem::path token_file;
  app.add_option("--http", http, "serve the web dashboard on ADDR:PORT (numeric; [IPv6]), or 'off'")
      ->capture_default_str();
  app.add_option("--http-fd", http_fd,
                 "serve the dashboard on this inherited listening TCP socket instead of binding "
                 "--http (aerie demo binds it outside its network namespace)")
      ->check(CLI::NonNegativeNumber);
  std::filesystem::path operator_key_file;
  app.add_option("--operator-key", operator_key_file,
                 "the operator's private key file (aerie keygen --role operator; mode 0600): the "
                 "dashboard signs the commands it is given with it (without: it only reads)");
  app.add_option("--http-token-file", token_file,
                 "write the dashboard's control token (random per start) to this file, mode 0600");
  if (const auto code = aerie::parse_command_line(app, argc, argv)) return *code;
  semaphore.lease = aerie::from_seconds(lease_s);

  std::optional<aerie::PrivateKey> key, operator_key;
  aerie::Roster roster;
  try {
    key = aerie::PrivateKey::load(key_file);
    roster = aerie::Roster::load(fleet_file);
    roster.check_own_key(aerie_msgs::header_t::GROUND_STATION, key->public_key(),
                         key_file.string());
    if (!operator_key_file.empty()) {
      operator_key = aerie::PrivateKey::load(operator_key_file);
      roster.check_own_key(aerie_msgs::header_t::OPERATOR, operator_key->public_key(),
                           operator_key_file.string());
    }
  } catch (const std::exception& e) {
    spdlog::error("aerie-gs: {}", e.what());
    return aerie::kExitBadInput;
  }

  // `ex` runs every node; `io` (the same executor unless --sim-clock) the relay's sockets.
  const auto setup = [&](aerie::Bus& bus, aerie::Executor& ex,
                         aerie::RealtimeExecutor& io) -> std::shared_ptr<void> {
    if (auto_start && arena_file.empty()) throw aerie::InputError("--auto-start needs --arena");
    if (!rtcm_serve.empty() && rtcm_source.empty()) {
      throw aerie::InputError("--rtcm-serve needs --rtcm-source (it serves the relayed frames)");
    }
    aerie::GroundStationOptions o;
    o.key = *key;
    o.roster = roster;
    if (!record.database.empty()) {
      o.record = record;
      o.record.flight_name = "aerie-gs";
    }
    if (!semaphore.database.empty()) o.semaphore = semaphore;
    if (!rtcm_source.empty()) {
      rtcm.source = aerie::RtcmSource::parse(rtcm_source);
      rtcm.stall_timeout = aerie::from_seconds(stall_s);
      rtcm.udp_enabled = !no_udp;
      if (!rtcm_serve.empty()) rtcm.serve = aerie::NtripCasterOptions::parse(rtcm_serve);
      o.rtcm_source = rtcm;
    }
    if (!arena_file.empty()) {
      o.arena = aerie::coverage::load_arena(arena_file);
      o.fleet = aerie::load_fleet(fleet_file);
      o.missions.replan = !no_replan;
      o.missions.auto_start = auto_start;
    }
    o.status_period = aerie::from_seconds(status_period_s);
    o.box_sensing = sim_clock;
    struct Held {
      std::unique_ptr<aerie::GroundStation> gs;
      std::unique_ptr<aerie::web::Dashboard> dashboard;  // destroyed first
      ~Held() { dashboard.reset(); }
    };
    auto held = std::make_shared<Held>();
    held->gs = std::make_unique<aerie::GroundStation>(bus, ex, &io, std::move(o));
    aerie::GroundStation& gs = *held->gs;
    if (gs.recorder() != nullptr) {
      gs.recorder()->record_event(aerie_msgs::header_t::GROUND_STATION, "gs_started",
                                  "aerie-gs started on " + options.bus_url);
    }
    if (http != "off" || http_fd >= 0) {
      aerie::web::DashboardOptions d;
      d.token = aerie::web::make_access_token();
      if (http_fd >= 0) {
        d.listen.inherited_fd = http_fd;
      } else {
        try {
          d.listen.endpoint = aerie::web::parse_endpoint(http);
        } catch (const std::invalid_argument& e) {
          throw aerie::InputError(std::string("--http: ") + e.what());
        }
      }
      if (!token_file.empty()) aerie::web::write_access_token(token_file, d.token);
      held->dashboard =
          std::make_unique<aerie::web::Dashboard>(gs, bus, ex, io, roster, operator_key, d);
      const auto at = held->dashboard->local_endpoint();
      const std::string host =
          at.address().is_v6() ? "[" + at.address().to_string() + "]" : at.address().to_string();
      std::cout << "aerie-gs: dashboard on http://" << host << ":" << at.port()
                << "/  control token " << d.token
                << (token_file.empty() ? "" : " (in " + token_file.string() + ")") << std::endl;
    }
    return held;
  };
  if (sim_clock) {
    return aerie::run_sim_node_process(
        options, roster,
        [&](aerie::Bus& bus, aerie::SimClockExecutor& ex, aerie::RealtimeExecutor& io) {
          // The flight log's rows go on the wall clock, which runs from the start, with the
          // simulated time beside them once the simulator's clock is heard.
          record.stamp_clock = &io;
          record.sim_time = [&ex]() -> std::optional<aerie::Time> {
            if (!ex.synced()) return std::nullopt;
            return ex.now();
          };
          return setup(bus, ex, io);
        });
  }
  return aerie::run_node_process(
      options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) { return setup(bus, ex, ex); });
}
