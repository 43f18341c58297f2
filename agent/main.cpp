// aerie-agent: the autonomy stack of one MAV (AgentNode) on its hardware interface.
//
// `--hal NAME` picks the hardware backend (agent/hal/hal_factory.hpp), which also decides the
// clock the process follows: today's only backend, `sim`, flies the MAV that aerie-sim serves over
// the bus and follows the simulator's clock, and renders the MAV's camera in this process from
// the world state aerie-sim publishes, as the scenario file of `--scenario` describes it (the
// same file aerie-sim runs; without it the MAV flies blind). The enu frame is the site's: the
// origin of the arena file (--arena) or --origin, and missions whose arena has another origin are
// refused. The tuning constants come from a parameter file (--params FILE; agent/agent_params.hpp,
// every one listed by --print-params); the command-line options below override it. The object
// detector's parameters, the ones tuned on the field, are a file of their own (--perception).
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "agent/agent_node.hpp"
#include "agent/agent_params.hpp"
#include "agent/fleet/rtcm_udp_link.hpp"
#include "agent/hal/hal_factory.hpp"
#include "agent/perception/perception_params.hpp"
#include "protocol/command_line.hpp"
#include "protocol/config.hpp"
#include "protocol/constants.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/node_key.hpp"
#include "protocol/node_process.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"

namespace {

// The enu origin of an arena YAML file (`origin: {latitude, longitude, height}`), without the
// planner (which the agent does not link). @throws ConfigError naming file, line and key.
aerie::Geodetic origin_of(const std::filesystem::path& arena) {
  const aerie::Config c = aerie::Config::load(arena);
  const aerie::Config o = c.child("origin");
  return {o.get<double>("latitude"), o.get<double>("longitude"), o.get_or<double>("height", 0.0)};
}

struct Agent {
  std::unique_ptr<aerie::Signer> signer;
  std::unique_ptr<aerie::Verifier> verifier;
  std::unique_ptr<aerie::AgentNode> node;
  std::unique_ptr<aerie::fleet::RtcmUdpLink> udp;
  Agent() = default;
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;
  // Says what the object search made of the camera's frames, and how regularly the control loop
  // ran.
  ~Agent() {
    if (!node) return;
    const aerie::pickup::SearchStats& s = node->objects().stats();
    spdlog::info(
        "object search: {} camera frames, {} located, {} dropped while detection was busy, {} "
        "not located, {} observations; slowest frame {:.1f} ms",
        s.frames, s.processed, s.dropped, s.failed, s.observations, 1e3 * s.busy_max_s);
    const aerie::control::LoopTiming::Summary t = node->control_timing().summary();
    spdlog::info(
        "control loop: {} ticks; wall time between ticks: median {:.2f} ms, 99th percentile "
        "{:.2f} ms, max {:.1f} ms; {} stalls (> 5x the median)",
        t.ticks, t.median_ms, t.p99_ms, t.max_ms, t.stalls);
  }
};

// The CPU time this process used [s] (user + system), for the end-of-run line.
double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aerie-agent: the on-board autonomy stack of one MAV"};
  aerie::NodeProcessOptions options;
  aerie::AgentConfig config;
  std::string hal = "sim";
  std::filesystem::path key_file, fleet_file, arena_file, params_file, perception_file;
  std::filesystem::path scenario_file;
  std::vector<double> origin;
  std::string udp_address = "0.0.0.0";
  int udp_port = aerie::kRtcmUdpPort;
  double fallback_s = aerie::to_seconds(config.link.fallback_after);
  double trial_s = aerie::to_seconds(config.trial.duration);
  int max_passes = config.trial.max_passes;
  app.add_flag_callback(
         "--print-params",
         [] {
           const std::vector<aerie::params::Spec> specs = aerie::agent_params().specs();
           aerie::params::print_table(std::cout, specs);
           throw CLI::Success();
         },
         "print every parameter of --params (name, type, unit, default, range, description) "
         "and exit")
      ->trigger_on_parse();
  app.add_flag_callback(
         "--print-params-yaml",
         [] {
           std::cout << "# aerie-agent parameters, every one at its default (written by "
                        "aerie-agent --print-params-yaml).\n# A file for --params may give any "
                        "subset; aerie-agent --print-params documents each key.\n"
                     << aerie::agent_params().yaml();
           throw CLI::Success();
         },
         "print a parameter file with every parameter at its default and exit")
      ->trigger_on_parse();
  app.add_option("--params", params_file,
                 "parameter file (YAML; --print-params lists the keys); the options below "
                 "override it")
      ->check(CLI::ExistingFile);
  app.add_option("--perception", perception_file,
                 "the object detector's parameter file (YAML: white balance, colour boxes, shape "
                 "thresholds; aerie detect --print-params-yaml); without it the defaults, which "
                 "are deploy/agent/perception.yaml")
      ->check(CLI::ExistingFile);
  app.add_option("--id", config.id, "agent id")
      ->required()
      ->check(CLI::Range(1, static_cast<int>(aerie_msgs::header_t::MAX_AGENT)));
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many wall seconds [s]")
      ->check(aerie::kFinitePositive);
  app.add_option("--hal", hal, aerie::hal::backends_help())
      ->check(CLI::IsMember(aerie::hal::backend_names()))
      ->capture_default_str();
  app.add_option("--scenario", scenario_file,
                 "sim backend: the scenario file aerie-sim runs; its camera keys and object "
                 "sizes are the camera this process renders (without it: no camera)")
      ->check(CLI::ExistingFile);
  app.add_option("--key", key_file,
                 "this agent's private key file (aerie keygen; mode 0600): it signs everything "
                 "it sends with it")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--fleet", fleet_file,
                 "fleet file: only its nodes section is read, the public keys and roles every "
                 "received message is checked against")
      ->required()
      ->check(CLI::ExistingFile);
  auto* arena_opt = app.add_option("--arena", arena_file,
                                   "arena YAML with an origin: the site's enu frame origin")
                        ->check(CLI::ExistingFile);
  app.add_option("--origin", origin, "enu frame origin: LATITUDE LONGITUDE HEIGHT [deg, deg, m]")
      ->expected(3)
      ->excludes(arena_opt);
  app.add_option("--rtcm-udp-address", udp_address,
                 "local IPv4 address of the RTK second link (0.0.0.0 receives broadcasts)")
      ->capture_default_str();
  app.add_option("--rtcm-udp-port", udp_port, "UDP port of the RTK second link; 0: off")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  auto* fallback_opt =
      app.add_option("--fallback-after", fallback_s,
                     "fly on alone after this long without the ground station's heartbeat [s]")
          ->check(aerie::kFinitePositive)
          ->capture_default_str();
  auto* trial_opt =
      app.add_option("--trial-duration", trial_s,
                     "be back on the ground at the launch point this long after START [s] "
                     "(trial.duration_s)")
          ->check(aerie::kFinitePositive)
          ->capture_default_str();
  auto* passes_opt =
      app.add_option("--max-passes", max_passes,
                     "passes over the region, then land at the launch point; 0: while the trial "
                     "lasts (trial.max_passes)")
          ->check(CLI::Range(0, 1000))
          ->capture_default_str();
  bool no_preflight = false;
  app.add_flag("--no-preflight", no_preflight,
               "take off without the estimator's pre-flight check (bench tests only)");
  if (const auto code = aerie::parse_command_line(app, argc, argv)) return *code;

  aerie::Geodetic frame_origin;
  aerie::hal::HalOptions hal_options;
  aerie::Roster roster;
  std::optional<aerie::PrivateKey> key;
  try {
    roster = aerie::Roster::load(fleet_file);
    key = aerie::PrivateKey::load(key_file);
    roster.check_own_key(config.id, key->public_key(), key_file.string());
    if (!params_file.empty()) config = aerie::load_agent_params(params_file, config);
    if (!perception_file.empty())
      config.perception = aerie::perception::load_perception_params(perception_file);
    if (fallback_opt->count() > 0) config.link.fallback_after = aerie::from_seconds(fallback_s);
    if (trial_opt->count() > 0) config.trial.duration = aerie::from_seconds(trial_s);
    if (passes_opt->count() > 0) config.trial.max_passes = max_passes;
    aerie::delivery::check_config(config.delivery);
    if (!scenario_file.empty()) {
      if (hal != "sim") throw aerie::InputError("--scenario is for the sim backend only");
      hal_options.sim_cameras = aerie::hal::load_scenario_cameras(scenario_file);
    }
    if (no_preflight) config.require_preflight = false;
    spdlog::info("aerie-agent {}: parameters from {}, perception from {}; fallback after {:.1f} s",
                 config.id, params_file.empty() ? "the defaults" : params_file.string(),
                 perception_file.empty() ? "the defaults" : perception_file.string(),
                 aerie::to_seconds(config.link.fallback_after));
    if (!arena_file.empty())
      frame_origin = origin_of(arena_file);
    else if (origin.size() == 3)
      frame_origin = {origin[0], origin[1], origin[2]};
    else
      throw aerie::InputError("the enu frame is needed: give --arena or --origin");
  } catch (const std::exception& e) {
    spdlog::error("aerie-agent: {}", e.what());
    return aerie::exit_code_of(e);
  }

  const int code = aerie::hal::run_on_hal(
      hal, options, hal_options, config.id, roster,
      [&](aerie::hal::Hal& h, aerie::Bus& bus, aerie::Executor& ex, aerie::RealtimeExecutor& io) {
        auto a = std::make_shared<Agent>();
        a->signer = std::make_unique<aerie::Signer>(config.id, *key);
        a->verifier = std::make_unique<aerie::Verifier>(roster);
        a->node = std::make_unique<aerie::AgentNode>(h, bus, ex, aerie::LocalFrame(frame_origin),
                                                     *a->signer, *a->verifier, config);
        if (udp_port != 0) {
          a->udp = std::make_unique<aerie::fleet::RtcmUdpLink>(
              io.io_context(), udp_address, static_cast<std::uint16_t>(udp_port),
              [node = a->node.get()](const aerie_msgs::rtcm_t& m) { node->link().rtcm(m); });
        }
        spdlog::info("aerie-agent {} on {}: {} HAL, frame origin {:.7f} {:.7f} {:.2f}", config.id,
                     options.bus_url, hal, frame_origin.latitude_deg, frame_origin.longitude_deg,
                     frame_origin.height_m);
        return a;
      });
  spdlog::info("aerie-agent {}: {:.1f} s of CPU time", config.id, cpu_seconds());
  return code;
}
