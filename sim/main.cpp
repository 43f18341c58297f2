// aerie-sim: the software-in-the-loop world as its own process (the real-time multi-process mode,
// sim/README.md). The world, every MAV's simulated HAL (served over LCM by a HalServer), the
// clock and ground-truth publisher, the base receiver and the heartbeat all run on a simulated
// clock (a LockstepExecutor) that a PacedLockstep advances at `--rate` times the wall clock; the
// real-time executor underneath runs the LCM bus and the base's RTCM 3 TCP server (on 127.0.0.1
// unless --rtcm-address says otherwise).
// Agents follow the simulated clock with a SimClockExecutor and fly through a RemoteHal.
// (Lockstep runs put World, SimHal and the agents in one process instead: sim/lockstep_rig.hpp.)
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <boost/asio/ip/address.hpp>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "protocol/channels.hpp"
#include "protocol/command_line.hpp"
#include "protocol/exit_codes.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/node_key.hpp"
#include "protocol/node_process.hpp"
#include "protocol/paced_lockstep.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"
#include "sim/follower_lag.hpp"
#include "sim/hal_server.hpp"
#include "sim/rtcm_base.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace {

struct Options {
  double rate = 1.0;
  double clock_rate_hz = 100;  // followers need a fine clock; the scenarios' 10 Hz is coarse
  std::optional<double> sim_duration_s;
  int rtcm_port = 7701;
  boost::asio::ip::address rtcm_address = boost::asio::ip::address_v4::loopback();
  bool direct_rtcm = false;
  double max_agent_lag_s = 0.1;  // 0: no back-pressure
  aerie::sim::HalServerOptions hal;
  std::string event_log;
};

// The simulated clock starts at the wall clock's time of the start, in whole milliseconds (so
// every sensor stamp is a whole number of microseconds).
aerie::Time start_time() {
  return std::chrono::floor<std::chrono::milliseconds>(aerie::RealtimeExecutor().now());
}

aerie::sim::Scenario with_clock_rate(aerie::sim::Scenario s, double rate_hz) {
  s.clock_rate_hz = rate_hz;
  return s;
}

struct SimProcess {
  SimProcess(aerie::sim::Scenario scenario, aerie::Bus& bus, aerie::RealtimeExecutor& wall,
             const Options& o, const aerie::PrivateKey& key, aerie::Roster roster)
      : signer(aerie_msgs::header_t::SIMULATOR, key),
        sim(start_time()),
        world(with_clock_rate(std::move(scenario), o.clock_rate_hz)),
        log_path(o.event_log) {
    world.on_event = [](const aerie::sim::Event& e) {
      spdlog::info("sim t={:.3f} {} body {} other {} value {:.3f} {}", e.t_s,
                   aerie::sim::event_kind_name(e.kind), e.body, e.other, e.value, e.detail);
    };
    // Construction order is the order of simultaneous events: physics step, clock and truth,
    // then the sensors (so a sample at t is taken after the step to t, and the clock message
    // for t goes out before the samples stamped t).
    world.start(sim);
    publisher.emplace(world, bus, sim, signer, o.rate);
    heartbeat.emplace(bus, sim, signer, aerie_msgs::heartbeat_t::ROLE_SIMULATOR);
    for (const aerie::sim::MavStart& m : world.scenario().mavs)
      servers.emplace(m.id, std::make_unique<aerie::sim::HalServer>(world, sim, bus, m.id, o.hal));
    const auto& b = world.scenario().base;
    base.emplace(b.position, b.station_id, b.arp_period_s, b.observation_period_s,
                 aerie::hal::derive_seed(world.scenario().seed, 50));
    if (o.rtcm_port >= 0) {
      server.emplace(wall.io_context(), static_cast<std::uint16_t>(o.rtcm_port), o.rtcm_address);
      spdlog::info("aerie-sim: RTCM 3 base stream on tcp://{}:{}", o.rtcm_address.to_string(),
                   server->port());
    }
    base->on_frame([this, direct = o.direct_rtcm](std::span<const std::uint8_t> f) {
      if (server) server->send(f);
      if (direct)
        for (auto& [id, s] : servers) s->hal().send_rtcm(f);
    });
    base->start(sim);
    pacer.emplace(sim, wall, o.rate);
    if (o.max_agent_lag_s > 0) hold_for_followers(bus, wall, o, std::move(roster));
    if (o.sim_duration_s) {
      pacer->stop_at(sim.now() + aerie::from_seconds(*o.sim_duration_s));
      pacer->on_stop = [&wall] { wall.stop(); };
    }
    spdlog::info(
        "aerie-sim: scenario '{}', seed {}, {} MAVs, {} objects, rate {}x{}, clock {} Hz, "
        "IMU {} per message{}",
        world.scenario().name, world.scenario().seed, world.mavs().size(), world.objects().size(),
        o.rate, o.rate == 0 ? " (as fast as possible)" : "", world.scenario().clock_rate_hz,
        o.hal.imu_batch, o.direct_rtcm ? ", RTCM fed to every receiver directly" : "");
  }

  // Back-pressure: the world holds while a follower (an agent, the ground station) lags its clock
  // by more than the bound, and says so (at the first hold, then every 10 s of wall time while it
  // goes on). Agents' flight commands bound their lag finely, their camera drivers' reports
  // (sim_link::kKindCameraDone) how far behind the frames drawn in the agent processes are; every
  // follower's signed heartbeat (checked against the roster; a forged one could only slow the
  // simulation) covers the rest.
  void hold_for_followers(aerie::Bus& bus, aerie::RealtimeExecutor& wall, const Options& o,
                          aerie::Roster roster) {
    lag.emplace(
        aerie::sim::FollowerLag::Options{.max_lag = aerie::from_seconds(o.max_agent_lag_s)});
    verifier.emplace(std::move(roster));
    heartbeats =
        bus.subscribe(std::string(aerie::channels::kHeartbeat), [this](const aerie::BusMessage& m) {
          const auto hb = aerie::decode<aerie_msgs::heartbeat_t>(m.data);
          if (!hb) return;
          using H = aerie_msgs::heartbeat_t;
          if (hb->role != H::ROLE_AGENT && hb->role != H::ROLE_GROUND_STATION) return;
          if (!verifier->verify(*hb, m.channel, std::nullopt).ok()) return;
          const std::string name = (hb->role == H::ROLE_AGENT ? "agent " : "ground station ") +
                                   std::to_string(hb->header.sender) + " heartbeats";
          lag->observe(name, aerie::from_utime(hb->header.utime), std::chrono::seconds(1),
                       std::chrono::steady_clock::now());
        });
    for (const auto& [id, s] : servers) {
      command_stream[id] = "agent " + std::to_string(id) + " commands";
      camera_stream[id] = "agent " + std::to_string(id) + " camera";
      const aerie::hal::CameraParams c = world.scenario().camera_for(id);
      camera_period[id] = aerie::from_seconds(c.enabled ? 1.0 / c.rate_hz : 0.0);
    }
    pacer->hold_while([this] {
      const auto now = std::chrono::steady_clock::now();
      for (const auto& [id, s] : servers) {
        lag->observe(command_stream[id], s->flying_command_stamp(), aerie::Duration::zero(), now);
        // Frames are drawn in the agent process, off its control loop: the world waits for them.
        lag->observe(camera_stream[id], s->camera_done_stamp(), camera_period[id], now);
      }
      return lag->behind(sim.now(), now);
    });
    pacer->on_hold_change = [this, rate = o.rate](bool holding) {
      if (holding && pacer->holds() == 1)
        spdlog::warn(
            "aerie-sim: {} lags the simulated clock by more than {:.3f} s: holding the world "
            "until it catches up (back-pressure: this machine carries less than {}x)",
            lag->lagging_stream(), aerie::to_seconds(lag->options().max_lag), rate);
    };
    pressure_report = wall.every(
        std::chrono::seconds(10),
        [this, last = std::uint64_t{0}, last_held = aerie::Duration{}]() mutable {
          if (pacer->holds() == last) return;
          spdlog::warn(
              "aerie-sim: back-pressure held the world {} times for {:.2f} s of the last 10 s "
              "(largest lag {:.3f} s: {}); achieved rate {:.2f}x",
              pacer->holds() - last, aerie::to_seconds(pacer->held() - last_held),
              aerie::to_seconds(lag->max_lag()), lag->max_lag_stream(), pacer->achieved_rate());
          last = pacer->holds();
          last_held = pacer->held();
        });
  }

  ~SimProcess() {
    if (lag)
      spdlog::info(
          "aerie-sim: back-pressure held the world {} times for {:.2f} s of wall time; largest "
          "lag {:.3f} s ({}; bound {:.3f} s); {} lagging followers went silent",
          pacer->holds(), aerie::to_seconds(pacer->held()), aerie::to_seconds(lag->max_lag()),
          lag->max_lag_stream(), aerie::to_seconds(lag->options().max_lag), lag->silences());
    spdlog::info(
        "aerie-sim: simulated {:.2f} s in {:.2f} s of wall time: real-time factor {:.3f} "
        "(asked {}), max lag {:.3f} s, {} resets dropping {:.3f} s, {} events",
        world.time_s(), aerie::to_seconds(pacer->wall_elapsed()), pacer->achieved_rate(),
        pacer->rate(), aerie::to_seconds(pacer->max_lag()), pacer->resets(),
        aerie::to_seconds(pacer->dropped_time()), world.events().size());
    spdlog::info("aerie-sim: {} RTCM frames ({} bytes)", base->frames_sent(), base->bytes_sent());
    for (const auto& [id, s] : servers) {
      const auto& st = s->stats();
      spdlog::info(
          "aerie-sim: MAV {} published imu {} msgs ({} samples), vio {}, gnss {}, range {}, "
          "battery {}, gripper {}, autopilot {}; actuator applied {}, lost {}, stale {}, "
          "undecodable {}, rtcm {} bytes",
          id, st.imu_messages, st.imu_samples, st.vio, st.gnss, st.range, st.battery, st.gripper,
          st.autopilot, st.actuator_received, st.actuator_lost, st.actuator_stale,
          st.actuator_undecodable, st.rtcm_bytes);
    }
    if (log_path.empty()) return;
    std::ofstream out(log_path);
    world.write_log(out);
  }

  aerie::Signer signer;
  aerie::LockstepExecutor sim;
  aerie::sim::World world;
  std::optional<aerie::sim::WorldPublisher> publisher;
  std::optional<aerie::HeartbeatNode> heartbeat;
  std::map<int, std::unique_ptr<aerie::sim::HalServer>> servers;
  std::optional<aerie::sim::RtcmBase> base;
  std::optional<aerie::sim::RtcmTcpServer> server;
  std::optional<aerie::PacedLockstep> pacer;
  std::optional<aerie::sim::FollowerLag> lag;
  std::optional<aerie::Verifier> verifier;
  aerie::Subscription heartbeats;
  std::map<int, std::string> command_stream, camera_stream;
  std::map<int, aerie::Duration> camera_period;  // [sim] between frames of each MAV's camera
  aerie::TimerHandle pressure_report;
  std::string log_path;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aerie-sim: the software-in-the-loop world of MAVs, objects and platform"};
  aerie::NodeProcessOptions options;
  Options o;
  std::string scenario_file;
  std::optional<std::int64_t> seed;
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this much wall time [s]")
      ->check(aerie::kFinitePositive);
  app.add_option("--sim-duration", o.sim_duration_s, "stop after this much simulated time [s]")
      ->check(aerie::kFinitePositive);
  app.add_flag_callback(
         "--print-scenario-keys",
         [] {
           aerie::params::print_table(std::cout, aerie::sim::scenario_keys());
           throw CLI::Success();
         },
         "print every key of the --scenario file (type, unit, default, range) and exit")
      ->trigger_on_parse();
  app.add_option("--scenario", scenario_file, "scenario YAML (deploy/scenarios/ch3.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "override the scenario's seed");
  app.add_option("--rate", o.rate,
                 "speed factor: simulated seconds per wall second (0: as fast as possible)")
      ->capture_default_str()
      ->check(aerie::kFiniteNonNegative);
  app.add_option("--clock-rate", o.clock_rate_hz,
                 "sim_clock_t per simulated second [Hz], overriding the scenario's")
      ->capture_default_str()
      ->check(aerie::kFinitePositive);
  app.add_option("--imu-batch", o.hal.imu_batch, "IMU samples per sim_imu_t message")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_flag("--direct-rtcm", o.direct_rtcm,
               "feed the base's RTCM to every simulated receiver directly (no relay needed)");
  app.add_option("--max-agent-lag", o.max_agent_lag_s,
                 "back-pressure: hold the world while an agent or the ground station lags the "
                 "simulated clock by more than this [s] (0: never)")
      ->capture_default_str()
      ->check(aerie::kFiniteNonNegative);
  app.add_option("--rtcm-port", o.rtcm_port,
                 "TCP port for the base's RTCM 3 stream (0: any free, -1: off)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 65535));
  std::string rtcm_address = o.rtcm_address.to_string();
  app.add_option("--rtcm-address", rtcm_address,
                 "numeric local address the base's RTCM 3 stream listens on (another host's "
                 "ground station reaches it on this host's field-network address)")
      ->capture_default_str();
  app.add_option("--event-log", o.event_log, "write the event log (crashes, pickups, ...) here");
  std::filesystem::path key_file, fleet_file;
  app.add_option("--key", key_file,
                 "the simulator's private key file (aerie keygen --role simulator; mode 0600): "
                 "it signs the simulated clock and its heartbeat")
      ->required();
  app.add_option("--fleet", fleet_file,
                 "fleet file whose nodes section holds the simulator's public key")
      ->required();
  if (const auto code = aerie::parse_command_line(app, argc, argv)) return *code;
  boost::system::error_code bad_address;
  o.rtcm_address = boost::asio::ip::make_address(rtcm_address, bad_address);
  if (bad_address) {
    spdlog::error("aerie-sim: --rtcm-address '{}' is not a numeric IPv4 or IPv6 address",
                  rtcm_address);
    return aerie::kExitBadInput;
  }
  std::optional<aerie::PrivateKey> key;
  std::optional<aerie::Roster> roster;
  try {
    key = aerie::PrivateKey::load(key_file);
    roster = aerie::Roster::load(fleet_file);
    roster->check_own_key(aerie_msgs::header_t::SIMULATOR, key->public_key(), key_file.string());
  } catch (const std::exception& e) {
    spdlog::error("aerie-sim: {}", e.what());
    return aerie::kExitBadInput;
  }
  return aerie::run_node_process(options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) {
    aerie::sim::Scenario s =
        scenario_file.empty() ? aerie::sim::Scenario{} : aerie::sim::Scenario::load(scenario_file);
    if (seed) s.seed = static_cast<std::uint64_t>(*seed);
    return std::make_shared<SimProcess>(std::move(s), bus, ex, o, *key, *roster);
  });
}
