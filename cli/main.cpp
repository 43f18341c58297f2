// aerie: the operator's command line. Plans, launches and inspects; it is not a node on the bus.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <boost/asio/signal_set.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/operator_reply_t.hpp"
#include "cli/campaign.hpp"
#include "cli/demo.hpp"
#include "cli/detect.hpp"
#include "cli/detect_ch1.hpp"
#include "cli/replay.hpp"
#include "coverage/arena.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/plan_io.hpp"
#include "coverage/planner.hpp"
#include "coverage/polygon.hpp"
#include "groundstation/flight_log.hpp"
#include "groundstation/ntrip_sourcetable.hpp"
#include "groundstation/operator_client.hpp"
#include "protocol/channels.hpp"
#include "protocol/command_line.hpp"
#include "protocol/config.hpp"
#include "protocol/exit_codes.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/signing.hpp"

namespace {

int show_arena(const std::filesystem::path& file) {
  using namespace aerie::coverage;
  const Arena arena = load_arena(file);
  fmt::print("arena {}\n", file.string());
  fmt::print("  enu origin      lat {:.7f}  lon {:.7f}  h {:.1f} m\n", arena.origin.latitude_deg,
             arena.origin.longitude_deg, arena.origin.height_m);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : arena.boundary.outer) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  fmt::print("  extent          {:.1f} m east x {:.1f} m north\n", xmax - xmin, ymax - ymin);
  fmt::print("  boundary        {} vertices, {} holes, {:.1f} m^2 without the holes\n",
             arena.boundary.outer.size(), arena.boundary.holes.size(), area(arena.boundary));
  fmt::print("  {:<14}  {:>8}  {:>10}\n", "keep-out", "vertices", "area m^2");
  for (const auto& k : arena.keepouts) {
    fmt::print("  {:<14}  {:>8}  {:>10.1f}\n", k.name, k.ring.size(),
               std::abs(signed_area(k.ring)));
  }
  if (arena.dropbox) {
    fmt::print("  drop box        e {:7.2f}  n {:7.2f}\n", arena.dropbox->x(), arena.dropbox->y());
  }
  for (const auto& [agent, p] : arena.launches) {
    fmt::print("  launch agent {:<2} e {:7.2f}  n {:7.2f}\n", agent, p.x(), p.y());
  }
  return 0;
}

struct PlanOptions {
  std::filesystem::path arena;
  std::optional<int> agents;  // unset: one per launch point in the arena, at least 1
  std::vector<double> altitudes;
  aerie::coverage::PlanParams params;
  std::filesystem::path out;
};

// Exit codes: 0 planned, 2 bad input (nothing written), 1 anything else.
int plan(const PlanOptions& o) {
  using namespace aerie::coverage;
  const auto t0 = std::chrono::steady_clock::now();
  const Arena arena = load_arena(o.arena);
  const int n = o.agents.value_or(std::max<int>(1, static_cast<int>(arena.launches.size())));
  const std::vector<AgentSpec> agents = default_agents(arena, n, o.params, o.altitudes);
  const Plan plan = plan_coverage(arena, agents, o.params);
  for (const std::string& w : plan.warnings) fmt::print(stderr, "aerie plan: warning: {}\n", w);
  const auto c0 = std::chrono::steady_clock::now();
  PlanFigures figures;
  figures.coverage_ratio = coverage_ratio(plan.area, plan_swaths(plan));
  figures.check_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
  const auto problems = validate_plan(plan, flyable_space(arena));
  fmt::print("plan {}  ({} MAVs, fov {:.0f} deg, overlap {:.2f}, {:.1f} m/s, {:.1f} m/s^2)\n",
             o.arena.string(), n, o.params.fov_deg, o.params.overlap, o.params.kinematics.speed,
             o.params.kinematics.acceleration);
  fmt::print("  decomposition: {}; shared by {}\n", plan.decomposition, plan.strategy);
  fmt::print("  {:>3}  {:>6}  {:>6}  {:>9}  {:>6}  {:>8}  {:>8}  {:>8}  {:>8}  {:>7}\n", "MAV",
             "alt m", "swath", "area m^2", "sweeps", "length m", "time s", "sweep m", "sweep s",
             "regions");
  double area = 0;
  int sweeps = 0;
  for (const AgentPlan& a : plan.agents) {
    fmt::print(
        "  {:>3}  {:>6.1f}  {:>6.2f}  {:>9.1f}  {:>6}  {:>8.1f}  {:>8.1f}  {:>8.1f}  {:>8.1f}  "
        "{:>7}\n",
        a.id, a.altitude_m, a.swath_m, a.area_m2, a.sweeps, a.length_m, a.time_s, a.sweep_length_m,
        a.sweep_time_s, a.regions.size());
    area += a.area_m2;
    sweeps += a.sweeps;
  }
  fmt::print("  {:>3}  {:>6}  {:>6}  {:>9.1f}  {:>6}  {:>8.1f}  {:>8}  {:>8.1f}\n", "all", "", "",
             area, sweeps, plan.total_length_m, "", plan.total_sweep_length_m);
  fmt::print("  free area {:.1f} m^2, makespan {:.1f} s, imbalance {:.3f}, coverage {:.4f}\n",
             plan.area.area_m2, plan.makespan_s, plan.imbalance, figures.coverage_ratio);
  fmt::print("  planning {:.1f} ms, coverage check {:.1f} ms\n", plan.planning_ms,
             figures.check_ms);
  for (const std::string& p : problems) fmt::print(stderr, "aerie plan: INVALID: {}\n", p);
  if (!o.out.empty()) {
    write_plan(o.out, plan, figures, arena, o.params);
    fmt::print("  wrote plan.json, plan.geojson, plan.svg and {} .plan files to {}\n",
               plan.agents.size(), o.out.string());
  }
  (void)t0;
  return problems.empty() ? 0 : 1;
}

// --- aerie log: the telemetry recorder's database ----------------------------------------------

struct LogOptions {
  std::filesystem::path db;
  std::optional<std::int64_t> flight;
  std::filesystem::path out;
  std::string bus = aerie::LcmBus::kDefaultUrl;
  double speed = 1.0;
};

std::string utc(std::int64_t utime) {
  const std::time_t t = static_cast<std::time_t>(utime / 1'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02} {:02}:{:02}:{:02}.{:03}", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, (utime / 1000) % 1000);
}

int log_list(const LogOptions& o) {
  const aerie::TelemetryDb db = aerie::open_log(o.db);
  fmt::print("{:>4}  {:<16}  {:<23}  {:>10}  {:>10}  {:>6}  {}\n", "id", "name", "start (UTC)",
             "duration s", "messages", "events", "notes");
  bool unclean = false;
  for (const aerie::FlightInfo& f : aerie::list_flights(db)) {
    unclean |= !f.end_utime;
    fmt::print("{:>4}  {:<16}  {:<23}  {:>10.1f}{} {:>10}  {:>6}  {}\n", f.id, f.name,
               utc(f.start_utime), static_cast<double>(f.last_utime - f.start_utime) * 1e-6,
               f.end_utime ? " " : "*", f.messages, f.events, f.notes);
  }
  if (unclean) fmt::print("(* the recorder did not stop cleanly: duration up to the last row)\n");
  return 0;
}

int log_summary(const LogOptions& o) {
  const aerie::TelemetryDb db = aerie::open_log(o.db);
  const aerie::FlightSummary s = aerie::summarize(db, o.flight);
  fmt::print("{} {}: {} messages", o.db.string(),
             o.flight ? fmt::format("flight {}", *o.flight)
                      : fmt::format("all {} flights", s.flights.size()),
             s.messages);
  if (s.messages > 0) {
    fmt::print(", {} .. {} UTC ({:.3f} s)", utc(s.first_utime), utc(s.last_utime),
               static_cast<double>(s.last_utime - s.first_utime) * 1e-6);
  }
  if (s.first_sim_utime) {
    fmt::print(", simulated {:.3f} s",
               static_cast<double>(*s.last_sim_utime - *s.first_sim_utime) * 1e-6);
  }
  fmt::print("\n");
  const auto table = [](const char* what, const std::vector<aerie::ChannelCount>& rows) {
    fmt::print("  {:<24}  {:>10}  {:>12}  {:>10}  {:>10}\n", what, "messages", "bytes", "rate Hz",
               "span s");
    for (const auto& c : rows) {
      fmt::print("  {:<24}  {:>10}  {:>12}  {:>10.2f}  {:>10.3f}\n", c.name, c.messages, c.bytes,
                 c.rate_hz(), static_cast<double>(c.last_utime - c.first_utime) * 1e-6);
    }
  };
  table("channel", s.channels);
  table("sender", s.senders);
  fmt::print("  {} events\n", s.events.size());
  for (const auto& e : s.events) {
    fmt::print("  {}  agent {:<4}  {:<16}  {}\n", utc(e.utime), e.agent, e.kind, e.text);
  }
  return 0;
}

int log_export(const LogOptions& o) {
  const aerie::TelemetryDb db = aerie::open_log(o.db);
  const std::uint64_t n = aerie::export_lcm_log(db, *o.flight, o.out);
  fmt::print("wrote {} messages of flight {} to {}\n", n, *o.flight, o.out.string());
  return 0;
}

int log_replay(const LogOptions& o) {
  const aerie::TelemetryDb db = aerie::open_log(o.db);
  aerie::RealtimeExecutor ex;
  aerie::LcmBus bus(o.bus);
  bus.attach(ex);
  aerie::LogReplayer replay(db, bus, ex, {*o.flight, o.speed}, [&] { ex.stop(); });
  boost::asio::signal_set signals(ex.io_context(), SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { ex.stop(); });
  ex.run();
  fmt::print("replayed {} messages of flight {} on {}{}\n", replay.published(), *o.flight, o.bus,
             replay.done() ? "" : " (interrupted)");
  return replay.refused() == 0 ? 0 : 1;
}

// --- aerie command: operator commands through the ground station -------------------------------

struct CommandOptions {
  std::filesystem::path key;
  std::filesystem::path fleet_file;
  std::string bus = aerie::LcmBus::kDefaultUrl;
  std::optional<int> agent;
  bool fleet = false;
  std::string kind;
  double timeout_s = 5;
  double resend_s = 0.5;
};

// Exit codes: 0 accepted, 1 refused by the ground station, 2 bad input, 3 no answer in time.
int operator_command(const CommandOptions& o) {
  constexpr std::int32_t kOperator = aerie_msgs::header_t::OPERATOR;
  const aerie::Roster roster = aerie::Roster::load(o.fleet_file);
  aerie::PrivateKey key = aerie::PrivateKey::load(o.key);
  roster.check_own_key(kOperator, key.public_key(), o.key.string());
  const aerie::Signer signer(kOperator, std::move(key));
  aerie::Verifier verifier(roster);
  const std::int32_t target = o.fleet ? aerie_msgs::command_t::FLEET : *o.agent;
  const std::int8_t kind = aerie::operator_command_kind(o.kind);

  aerie::RealtimeExecutor ex;
  aerie::LcmBus bus(o.bus);
  bus.attach(ex);
  aerie::OperatorClientOptions co;
  co.resend_period = aerie::from_seconds(o.resend_s);
  aerie::OperatorClient client(bus, ex, signer, verifier, co);
  std::optional<aerie_msgs::operator_reply_t> answer;
  const std::int64_t request = client.request(target, kind, [&](const auto& r) {
    answer = r;
    ex.stop();
  });
  aerie::TimerHandle deadline = ex.after(aerie::from_seconds(o.timeout_s), [&] { ex.stop(); });
  boost::asio::signal_set signals(ex.io_context(), SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { ex.stop(); });
  ex.run();
  if (!answer) {
    if (client.unverified() > 0) {
      fmt::print(stderr,
                 "aerie command: {} message(s) of the ground station could not be verified with "
                 "the keys of {}; the request may have been executed\n",
                 client.unverified(), o.fleet_file.string());
    }
    if (!client.heard_ground_station()) {
      fmt::print(stderr,
                 "aerie command: no signed heartbeat of the ground station on {} within {:.1f} s: "
                 "nothing sent (is aerie-gs running, with the fleet file of {}?)\n",
                 o.bus, o.timeout_s, o.fleet_file.string());
      return 3;
    }
    fmt::print(stderr,
               "aerie command: no answer from the ground station on {} within {:.1f} s ({} "
               "sends); is aerie-gs running with --arena and the same fleet file?\n",
               o.bus, o.timeout_s, client.sends(request));
    return 3;
  }
  if (answer->accepted) {
    fmt::print("accepted: {} (request {})\n", answer->reason, request);
    return 0;
  }
  fmt::print(stderr, "refused: {} (request {})\n", answer->reason, request);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aerie: operator command line of the Aerie ground station"};
  app.require_subcommand(1);

  std::filesystem::path arena_file;
  auto* arena = app.add_subcommand("arena", "read an arena file and print it in the enu frame");
  arena->add_option("ARENA", arena_file, "arena GeoJSON file")
      ->required()
      ->check(CLI::ExistingFile);

  std::filesystem::path key_file;
  std::optional<int> key_id;
  std::string key_role;
  bool force = false;
  auto* keygen = app.add_subcommand(
      "keygen",
      "write a node's new Ed25519 private key (PEM, mode 0600) and print its line for the nodes "
      "section of the fleet file");
  keygen->add_option("FILE", key_file, "private key file to write")->required();
  keygen->add_option("--role", key_role, "the node's role")
      ->required()
      ->check(CLI::IsMember({"agent", "ground_station", "simulator", "operator"}));
  keygen->add_option("--id", key_id,
                     "node id: the agent's id (1.." +
                         std::to_string(aerie_msgs::header_t::MAX_AGENT) +
                         "); the other roles have a fixed id");
  keygen->add_flag("--force", force, "replace an existing file");

  PlanOptions po;
  auto* plan_cmd = app.add_subcommand("plan", "plan the coverage of an arena by N MAVs");
  plan_cmd->add_option("ARENA", po.arena, "arena file (GeoJSON, or YAML: see README)")->required();
  plan_cmd->add_option("--agents,-n", po.agents,
                       "number of MAVs 1.." + std::to_string(aerie::coverage::kMaxAgents) +
                           " (default: one per launch point)");
  plan_cmd->add_option("--altitude", po.altitudes,
                       "altitude [m]: one value (then + --altitude-step per MAV) or one per MAV");
  plan_cmd->add_option("--altitude-step", po.params.altitude_step_m, "altitude added per MAV [m]")
      ->capture_default_str();
  plan_cmd->add_option("--fov", po.params.fov_deg, "camera lateral field of view [deg]")
      ->capture_default_str();
  plan_cmd
      ->add_option("--aspect", po.params.aspect,
                   "camera footprint length along track / width across track, (0, 1]")
      ->capture_default_str();
  plan_cmd->add_option("--overlap", po.params.overlap, "view overlap between sweeps, 0..1")
      ->capture_default_str();
  plan_cmd->add_option("--speed", po.params.kinematics.speed, "speed limit [m/s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  plan_cmd->add_option("--accel", po.params.kinematics.acceleration, "acceleration limit [m/s^2]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  plan_cmd->add_option("--out,-o", po.out,
                       "directory for plan.json, plan.geojson, plan.svg, *.plan");

  aerie::cli::DemoOptions demo;
  demo.source_dir = AERIE_SOURCE_DIR;
  auto* demo_cmd = app.add_subcommand(
      "demo", "fly a whole simulated mission (sim, ground station, agents) and score it");
  demo_cmd->add_option("--agents,-n", demo.agents, "number of MAVs (default: the scenario's)");
  demo_cmd->add_option("--seed", demo.seed, "scenario seed (default: the scenario's)");
  demo_cmd->add_option("--rate", demo.rate, "simulated / wall time (multi-process mode)")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  demo_cmd->add_option("--duration", demo.duration_s, "simulated seconds at most")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  demo_cmd
      ->add_option("--passes", demo.passes,
                   "passes over its region each MAV flies, then lands (0: while time lasts)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  demo_cmd->add_flag("--no-pickup{false}", demo.pickup,
                     "the MAVs look, track and report objects but pick none (pickup.enabled off): "
                     "the exploration alone");
  demo_cmd->add_flag(
      "--no-bus-log{false}", demo.bus_log,
      "write no OUT/bus.lcmlog (flight.db stays; `aerie log export` makes an LCM log "
      "of what it recorded)");
  demo_cmd->add_flag("--lockstep", demo.lockstep,
                     "everything in this process on the simulated clock (deterministic)");
  demo_cmd->add_option("--kill-gs-at", demo.kill_gs_at_s,
                       "kill the ground station this many simulated seconds after START");
  demo_cmd->add_option("--fault", demo.faults,
                       "--lockstep: inject KIND@T[:ARG] (gs-killed, mav-lost[:ID], rtk-link-down, "
                       "corrections-stopped, packet-loss[:P]; T after START); repeatable");
  demo_cmd->add_option("--out,-o", demo.out, "directory for summary.json, events.log, flight.db")
      ->capture_default_str();
  demo_cmd->add_option("--bus", demo.bus_url, "LCM URL of the multi-process run")
      ->capture_default_str();
  demo_cmd->add_option("--scenario", demo.scenario, "simulator scenario (default: deploy/)");
  demo_cmd->add_option("--arena", demo.arena, "arena file (default: deploy/)");
  demo_cmd->add_option("--fleet", demo.fleet, "fleet file (default: deploy/)");
  demo_cmd->add_option("--http", demo.http,
                       "serve the ground station's web dashboard on ADDR:PORT (multi-process "
                       "mode; the control token goes to OUT/http-token)");
  demo_cmd->add_option("--netns", demo.netns_prefix,
                       "run aerie-sim, aerie-gs and agent N in the network namespaces PREFIX-sim, "
                       "PREFIX-gs, PREFIX-mavN (as root; deploy/netns-fleet.sh makes them)");
  demo_cmd
      ->add_option("--rtcm-address", demo.rtcm_address,
                   "where aerie-sim serves the simulated base's RTCM stream and aerie-gs reads "
                   "it (across namespaces: the simulator's address)")
      ->capture_default_str();
  demo_cmd->add_flag("!--no-auto-start", demo.auto_start,
                     "do not start the mission automatically: the operator starts it (dashboard "
                     "or aerie command --fleet start; multi-process mode)");

  aerie::cli::CampaignOptions campaign;
  campaign.source_dir = AERIE_SOURCE_DIR;
  auto* campaign_cmd = app.add_subcommand(
      "campaign", "run seeded lockstep trials in parallel and aggregate them (or emit or merge)");
  campaign_cmd
      ->add_option("--scenario", campaign.scenario, "scenario file, or a name in deploy/scenarios/")
      ->capture_default_str();
  campaign_cmd->add_option("--seeds", campaign.seeds, "seeds: 1-100, 1,4,7-9");
  campaign_cmd->add_option("--fault", campaign.faults,
                           "every trial's fault KIND@T[:ARG] (see aerie demo --help); repeatable");
  campaign_cmd->add_option(
      "--fault-set", campaign.fault_sets,
      "a fault set every seed runs with: none, or KIND@T[:ARG],... ; repeatable (a table of the "
      "sets side by side at the end, OUT/fault-table.md)");
  campaign_cmd->add_flag("--fault-table", campaign.fault_table,
                         "fault sets none, gs-killed@60, mav-lost@60, rtk-link-down@60, "
                         "corrections-stopped@60 and packet-loss@0:0.3 (before any --fault-set)");
  campaign_cmd->add_option("--jobs,-j", campaign.jobs, "trials at once (0: every core)")
      ->capture_default_str();
  campaign_cmd->add_option("--duration", campaign.duration_s, "simulated seconds per trial")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  campaign_cmd->add_option("--agents,-n", campaign.agents, "number of MAVs")->capture_default_str();
  campaign_cmd->add_option("--arena", campaign.arena, "arena file (default: the demo's)");
  campaign_cmd->add_option("--fleet", campaign.fleet, "fleet file (default: the demo's)");
  campaign_cmd->add_option("--out,-o", campaign.out, "results folder (trials in OUT/trials/)")
      ->capture_default_str();
  campaign_cmd->add_option("--emit-jobs", campaign.emit_jobs,
                           "write the trials' commands to FILE (GNU parallel) and FILE.sbatch "
                           "(Slurm job array) instead of running them");
  campaign_cmd->add_option("--merge", campaign.merge, "fold the trials in these folders into --out")
      ->expected(1, -1);

  LogOptions lo;
  aerie::cli::DetectOptions detect;
  auto* detect_cmd = aerie::cli::add_detect_command(app, detect);

  auto* log_cmd = app.add_subcommand("log", "inspect, export and replay a telemetry database");
  log_cmd->require_subcommand(1);
  auto* log_list_cmd = log_cmd->add_subcommand("list", "the flights: start, duration, counts");
  log_list_cmd->add_option("DB", lo.db, "telemetry database (aerie-gs --record)")->required();
  auto* log_summary_cmd =
      log_cmd->add_subcommand("summary", "messages per channel and sender, rates, events");
  log_summary_cmd->add_option("DB", lo.db, "telemetry database")->required();
  log_summary_cmd->add_option("--flight", lo.flight, "only this flight (default: all)");
  auto* log_export_cmd = log_cmd->add_subcommand("export", "write a flight as an LCM log file");
  log_export_cmd->add_option("DB", lo.db, "telemetry database")->required();
  log_export_cmd->add_option("--flight", lo.flight, "flight id")->required();
  log_export_cmd->add_option("OUT", lo.out, "LCM log file to write (.lcmlog)")->required();
  auto* log_replay_cmd =
      log_cmd->add_subcommand("replay", "publish a flight on a bus with its original timing");
  log_replay_cmd->add_option("DB", lo.db, "telemetry database")->required();
  log_replay_cmd->add_option("--flight", lo.flight, "flight id")->required();
  log_replay_cmd->add_option("--bus", lo.bus, "LCM URL to publish on")->capture_default_str();
  log_replay_cmd->add_option("--speed", lo.speed, "time scale: 2 plays twice as fast")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();

  aerie::cli::ReplayOptions ro;
  auto* replay_cmd = aerie::cli::add_replay_command(app, ro);

  CommandOptions co;
  auto* command_cmd = app.add_subcommand(
      "command",
      "send a signed operator command to one MAV or the fleet through the ground station; exit 0 "
      "accepted, 1 refused, 2 bad input, 3 no answer in time");
  command_cmd
      ->add_option("--key", co.key,
                   "the operator's private key file (aerie keygen --role operator; mode 0600)")
      ->required();
  command_cmd
      ->add_option("--fleet-file", co.fleet_file,
                   "fleet file: its nodes section (the operator's and the ground station's "
                   "public keys) is read")
      ->required();
  command_cmd->add_option("--bus", co.bus, "LCM URL of the fleet bus")->capture_default_str();
  auto* agent_opt = command_cmd->add_option("--agent", co.agent, "target MAV id")
                        ->check(CLI::Range(1, static_cast<int>(aerie_msgs::header_t::MAX_AGENT)));
  auto* fleet_opt = command_cmd->add_flag("--fleet", co.fleet, "target every MAV");
  agent_opt->excludes(fleet_opt);
  command_cmd->add_option("COMMAND", co.kind, "start, pause, resume, abort, land or return")
      ->required()
      ->check(CLI::IsMember({"start", "pause", "resume", "abort", "land", "return"}));
  command_cmd->add_option("--timeout", co.timeout_s, "give up without an answer after [s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  command_cmd->add_option("--resend", co.resend_s, "re-send period until answered [s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();

  std::string caster_url;
  double caster_timeout_s = 10;
  auto* rtk_cmd = app.add_subcommand("rtk", "RTK correction services");
  rtk_cmd->require_subcommand(1);
  auto* sourcetable_cmd = rtk_cmd->add_subcommand(
      "sourcetable",
      "list an NTRIP caster's mount points: name, format, position, whether it wants GGA (VRS)");
  sourcetable_cmd->add_option("URL", caster_url, "ntrip://[USER[:PASSWORD]@]HOST:PORT")->required();
  sourcetable_cmd->add_option("--timeout", caster_timeout_s, "give up after this long [s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();

  try {
    app.parse(argc, argv);

  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "aerie: {} (see --help)\n", e.what());
    return 2;
  }
  if (command_cmd->parsed() && !co.agent && !co.fleet) {
    fmt::print(stderr, "aerie command: give the target: --agent N or --fleet (see --help)\n");
    return 2;
  }
  try {
    if (plan_cmd->parsed()) {
      try {
        return plan(po);
      } catch (const aerie::coverage::ArenaError& e) {
        fmt::print(stderr, "aerie plan: {}\n", e.what());
        return 2;
      } catch (const aerie::coverage::PlanError& e) {
        fmt::print(stderr, "aerie plan: {}: {}\n", po.arena.string(), e.what());
        return 2;
      } catch (const aerie::ConfigError& e) {
        fmt::print(stderr, "aerie plan: {}\n", e.what());
        return 2;
      }
    }
    if (log_cmd->parsed()) {
      try {
        if (log_list_cmd->parsed()) return log_list(lo);
        if (log_summary_cmd->parsed()) return log_summary(lo);
        if (log_export_cmd->parsed()) return log_export(lo);
        if (log_replay_cmd->parsed()) return log_replay(lo);
      } catch (const std::exception& e) {
        fmt::print(stderr, "aerie log: {}\n", e.what());
        return 2;
      }
    }
    if (command_cmd->parsed()) {
      try {
        return operator_command(co);
      } catch (const std::exception& e) {
        fmt::print(stderr, "aerie command: {}\n", e.what());
        return 2;
      }
    }
    if (sourcetable_cmd->parsed()) {
      try {
        const auto table = aerie::ntrip::fetch_sourcetable(
            caster_url, std::chrono::milliseconds(static_cast<long>(caster_timeout_s * 1000)));
        fmt::print("{:<20} {:<14} {:<28} {:>10} {:>11}  {:<4} {}\n", "MOUNT", "FORMAT", "DETAILS",
                   "LATITUDE", "LONGITUDE", "GGA", "AUTH");
        for (const auto& m : table.streams) {
          fmt::print("{:<20} {:<14} {:<28} {:>10.4f} {:>11.4f}  {:<4} {}\n", m.mount, m.format,
                     m.format_details.substr(0, 28), m.latitude_deg, m.longitude_deg,
                     m.nmea ? "yes" : "no", m.authentication.empty() ? "?" : m.authentication);
        }
        fmt::print(stderr, "aerie rtk sourcetable: {} mount points\n", table.streams.size());
        return 0;
      } catch (const std::invalid_argument& e) {
        fmt::print(stderr, "aerie rtk sourcetable: {}\n", e.what());
        return aerie::kExitBadInput;
      } catch (const std::exception& e) {
        fmt::print(stderr, "aerie rtk sourcetable: {}\n", e.what());
        return aerie::kExitFailure;
      }
    }
    if (demo_cmd->parsed()) return aerie::cli::run_demo(demo);
    if (campaign_cmd->parsed()) {
      campaign.aerie = std::filesystem::read_symlink("/proc/self/exe");
      return aerie::cli::run_campaign(campaign);
    }
    if (replay_cmd->parsed()) return aerie::cli::run_replay(ro);
    if (detect_cmd->parsed()) {
      if (!detect.ch1) return aerie::cli::run_detect(detect);
      return aerie::cli::detect_ch1({.camera = detect.camera,
                                     .altitude_m = detect.altitude_m,
                                     .images = detect.images,
                                     .json = detect.json,
                                     .draw = detect.draw,
                                     .params = detect.params});
    }
    if (arena->parsed()) return show_arena(arena_file);
    if (keygen->parsed()) {
      if (std::filesystem::exists(key_file) && !force) {
        fmt::print(stderr, "aerie keygen: {} exists; pass --force to replace it\n",
                   key_file.string());
        return 1;
      }
      const aerie::Role role = *aerie::role_from_key(key_role);
      const std::optional<std::int32_t> fixed = aerie::fixed_id(role);
      if (fixed && key_id && *key_id != *fixed) {
        fmt::print(stderr, "aerie keygen: the {}'s id is {}, not {}\n", key_role, *fixed, *key_id);
        return 2;
      }
      if (!fixed && (!key_id || !aerie::id_fits_role(*key_id, role))) {
        fmt::print(stderr, "aerie keygen: an agent needs --id 1..{}\n",
                   aerie_msgs::header_t::MAX_AGENT);
        return 2;
      }
      const aerie::PrivateKey key = aerie::PrivateKey::generate();
      key.save(key_file);
      const aerie::RosterNode node{fixed ? *fixed : *key_id, role, key.public_key()};
      fmt::print(stderr, "aerie keygen: wrote the private key of {} {} to {} (mode 0600)\n",
                 key_role, node.id, key_file.string());
      fmt::print("{}\n", aerie::Roster::yaml_line(node));
      return 0;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie: {}\n", e.what());
    return aerie::exit_code_of(e);
  }
  return 0;
}
