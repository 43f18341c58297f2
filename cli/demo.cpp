#include "cli/demo.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/ip/address.hpp>
#include <boost/asio/signal_set.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "cli/demo_landing.hpp"
#include "cli/loopback_multicast.hpp"
#include "cli/run_report_html.hpp"
#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/atomic_file.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/config.hpp"
#include "protocol/exit_codes.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/lcm_log_writer.hpp"
#include "protocol/message_io.hpp"
#include "protocol/points_table.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/sim_clock_executor.hpp"
#include "sil/fault_plan.hpp"
#include "sil/lockstep_mission.hpp"
#include "sim/scenario.hpp"
#include "web/http_server.hpp"

namespace aerie::cli {

namespace {

using namespace std::chrono_literals;

std::filesystem::path resolve(const DemoOptions& o, const std::filesystem::path& given,
                              const char* fallback) {
  return given.empty() ? o.source_dir / fallback : given;
}

struct Outcome {
  sil::MissionScore score;
  double sim_time_s = 0;
  double wall_time_s = 0;
  int collisions = 0;
  int crashes = 0;
  bool all_landed = false;
  double planned_makespan_s = 0;
  std::optional<double> killed_at_s;
  std::optional<int> interrupted_by;         // the signal that ended the run early
  std::optional<sil::LandingScore> landing;  // Challenge 1 (cli/demo_landing.hpp)
  std::optional<int> aborts;
};

std::string signal_name(int signo) {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "signal " + std::to_string(signo);
  }
}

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
  j["interrupted"] = r.interrupted_by.has_value();
  j["interrupted_by"] =
      r.interrupted_by ? nlohmann::json(signal_name(*r.interrupted_by)) : nlohmann::json(nullptr);
  const sil::MissionScore& s = r.score;
  j["discs_delivered"] = s.discs_delivered;
  j["discs_in_box"] = s.discs_in_box;
  j["discs_in_zone"] = s.discs_in_zone;
  j["points"] = s.points;
  j["detections"] = s.detections;
  j["pick_attempts"] = s.pick_attempts;
  j["touches"] = s.touches;
  j["picks"] = s.picks;
  j["discs_lost"] = s.discs_lost;
  j["dropbox_violations"] = s.dropbox_violations;
  nlohmann::json agents = nlohmann::json::array();
  for (const sil::AgentScore& a : r.score.agents) {
    agents.push_back({{"id", a.id},
                      {"distance_m", a.distance_m},
                      {"final_state", a.final_state},
                      {"rtk_fix_fraction", a.rtk_fix_fraction},
                      {"position_rmse_m", a.position_rmse_m},
                      {"delivered", a.delivered},
                      {"points", a.points},
                      {"picks", a.picks},
                      {"pick_attempts", a.pick_attempts},
                      {"touches", a.touches},
                      {"lost", a.lost},
                      {"detections", a.detections}});
  }
  j["agents"] = agents;
  if (r.landing) add_landing_summary(j, *r.landing, r.aborts);
  return j;
}

void print_summary(const Outcome& r) {
  fmt::print(
      "summary: simulated {:.1f} s in {:.1f} s wall ({:.0f}x); coverage {:.3f}; exploration "
      "makespan {:.1f} s (planned {:.1f} s); min separation {}; collisions {}; crashes {}\n",
      r.sim_time_s, r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0,
      r.score.coverage_ratio, r.score.exploration_makespan_s, r.planned_makespan_s,
      r.score.min_separation_m < 1e8 ? fmt::format("{:.2f} m", r.score.min_separation_m)
                                     : std::string("- (no two MAVs airborne)"),
      r.collisions, r.crashes);
  const sil::MissionScore& s = r.score;
  fmt::print(
      "trial: {} discs delivered ({} in the box, {} in the zone), {} points; {} detections, {} "
      "pick attempts, {} touches, {} picks, {} lost; drop box violations {}\n",
      s.discs_delivered, s.discs_in_box, s.discs_in_zone, s.points, s.detections, s.pick_attempts,
      s.touches, s.picks, s.discs_lost, s.dropbox_violations);
  for (const sil::AgentScore& a : r.score.agents)
    fmt::print(
        "  agent {}: {:<8} flew {:6.1f} m, RTK fixed {:5.1f} %, position RMSE {:.3f} m; "
        "delivered {} ({} points), picks {}/{} attempts\n",
        a.id, a.final_state, a.distance_m, 100 * a.rtk_fix_fraction, a.position_rmse_m, a.delivered,
        a.points, a.picks, a.pick_attempts);
  if (r.landing) print_landing(*r.landing, r.aborts);
}

// The run's exit code: every agent landed, no crash, no collision; on Challenge 1 on the deck.
int exit_code(const Outcome& r) {
  const bool ok = r.all_landed && r.collisions == 0 && r.crashes == 0 &&
                  (!r.landing || landing_succeeded(*r.landing));
  return ok ? 0 : 1;
}

// report.html from the run's flight log, and the summary table on the terminal. Returns false
// (and says why) when the flight log cannot be read or the report not written.
bool write_report(const std::filesystem::path& out, const nlohmann::json& summary,
                  const sil::MissionScore& score) {
  try {
    const RunReport report = write_run_report(out, summary);
    fmt::print("{}wrote {}\n", summary_table(report, score), (out / "report.html").string());
    return true;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie demo: report.html: {}\n", e.what());
    return false;
  }
}

// The faults asked for, each with when it was injected (null if the run ended first).
nlohmann::json faults_json(std::vector<sil::Fault> asked,
                           const std::vector<sil::InjectedFault>& injected) {
  nlohmann::json out = nlohmann::json::array();
  std::vector<bool> used(injected.size(), false);
  for (const sil::Fault& f : asked) {
    nlohmann::json j = {{"spec", sil::to_spec(f)},
                        {"kind", sil::fault_kind_name(f.kind)},
                        {"at_s", f.at_s},
                        {"injected_at_s", nullptr}};
    for (std::size_t i = 0; i < injected.size(); ++i) {
      const sil::Fault& g = injected[i].fault;
      if (used[i] || g.kind != f.kind || g.at_s != f.at_s) continue;
      used[i] = true;
      j["spec"] = sil::to_spec(g);  // with the MAV chosen for mav-lost
      j["injected_at_s"] = injected[i].t_s;
      break;
    }
    out.push_back(j);
  }
  return out;
}

// An SQLite file of an earlier run in the output folder, with its WAL and shared-memory files.
void remove_database(const std::filesystem::path& file) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(file.string() + suffix);
}

// The agents' trial (trial.duration_s, from the fleet's START): the run's duration less the time
// before START (pre-flight checks, 10-30 s), so they search while it lasts and are on the ground
// at their launch points before it ends.
double agent_trial_s(const DemoOptions& o) {
  constexpr double kBeforeStartS = 45;
  return std::max(o.duration_s - kBeforeStartS, o.duration_s / 2);
}

int run_lockstep(const DemoOptions& o, sim::Scenario scenario, coverage::Arena arena,
                 FleetConfig fleet, std::vector<sil::Fault> faults) {
  std::filesystem::create_directories(o.out);
  const auto wall_start = std::chrono::steady_clock::now();
  sil::LockstepMissionOptions mo;
  const std::filesystem::path lease_db = o.out / "semaphore.db";
  remove_database(lease_db);
  mo.semaphore_db = lease_db;
  mo.agent.trial.duration = from_seconds(agent_trial_s(o));
  mo.agent.trial.max_passes = o.passes;
  mo.agent.targets.enabled = o.pickup;
  mo.faults = faults;
  mo.on_fault = [](const sil::Fault& f, double t_s) {
    fmt::print("t={:6.1f} s  fault {}\n", t_s, sil::to_spec(f));
  };
  std::unique_ptr<Recorder> recorder;
  mo.on_gs_event = [&recorder](const aerie::Event& e) {
    if (recorder) recorder->record_event(e.agent, name_of(e.level), e.text);
  };
  sil::LockstepMission mission(std::move(scenario), mo);
  const std::filesystem::path flight_db = o.out / "flight.db";
  remove_database(flight_db);
  RecorderOptions ro;
  ro.database = flight_db;
  ro.flight_name = "demo";
  ro.notes = fmt::format("aerie demo --lockstep, {} agents, seed {}", o.agents,
                         mission.world().scenario().seed);
  ro.checkpoint_pages = 0;  // no background thread: the lockstep run stays deterministic
  // The whole run is on the simulated clock: each row's stamp is its simulated time.
  ro.sim_time = [&mission]() -> std::optional<Time> { return mission.executor().now(); };
  recorder = std::make_unique<Recorder>(mission.bus(), mission.executor(), ro);
  std::optional<LcmLogWriter> lcm_log;
  if (o.bus_log)
    lcm_log.emplace(mission.bus(), o.out / "bus.lcmlog",
                    [&mission] { return mission.executor().now(); });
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
  if (lcm_log) lcm_log->commit();
  r.sim_time_s = to_seconds(mission.executor().now() - t0);
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.score = mission.score();
  r.collisions = mission.count_events(aerie_msgs::sim_event_kind_t::COLLISION);
  r.crashes = mission.count_events(aerie_msgs::sim_event_kind_t::CRASH);
  if (mission.world().scenario().platform.enabled) {
    r.landing = mission.landing_score();
    r.aborts = 0;
    for (int id : mission.agent_ids()) *r.aborts += mission.agent(id).platform_landing().aborts();
  }
  {
    std::ostringstream events;
    mission.world().write_log(events);
    write_file_atomically(o.out / "events.log", events.str());
  }
  nlohmann::json summary = summary_json(o, mission.world().scenario().seed, r);
  summary["faults"] = faults_json(faults, mission.injected_faults());
  summary["radio_messages_lost"] = mission.radio().dropped();
  write_file_atomically(o.out / "summary.json", summary.dump(2) + "\n");
  print_summary(r);
  fmt::print("wrote {}\n", (o.out / "summary.json").string());
  const bool reported = write_report(o.out, summary, r.score);
  return reported ? exit_code(r) : 1;
}

// The full path of `name` on PATH (then /usr/sbin and /sbin, where Debian keeps iproute2's `ip`
// for root). @throws std::runtime_error when there is none.
std::string program_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(std::string(path != nullptr ? path : "") + ":/usr/sbin:/sbin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw std::runtime_error("no '" + name + "' program on PATH (iproute2, for --netns)");
}

// A process of the demo, its output in `log`; SIGTERM then SIGKILL (after 5 s) end it when it
// is destroyed, and the kernel sends it SIGKILL when the demo dies without doing so (kill -9).
// SIGINT, SIGTERM and SIGHUP of the demo are handled (run_processes), so they reach the children
// only this way: stopped in order, the summary written. `host` goes before the command line
// (`ip netns exec NAME`, which execs it in the same process), empty for this host.
std::unique_ptr<ChildProcess> launch(std::vector<std::string> argv,
                                     const std::filesystem::path& log,
                                     const std::vector<std::string>& host) {
  ChildOptions o;
  argv.insert(argv.begin(), host.begin(), host.end());
  o.argv = std::move(argv);
  o.log = log;
  return std::make_unique<ChildProcess>(std::move(o));
}

// The simulator's events heard on the bus, counted by kind. Each sim_event_t carries how many of
// its kind came before it, so a lost message is still counted when a later one of its kind
// arrives; header.seq counts all of them, so the number that never arrived is known too.
class SimEventCounts {
 public:
  void add(const aerie_msgs::sim_event_t& m) {
    int& n = by_kind_[m.kind.value];
    n = std::max(n, m.kind_count);
    ++received_;
    last_seq_ = std::max(last_seq_, m.header.seq);
  }
  int count(std::int8_t kind) const {
    const auto it = by_kind_.find(kind);
    return it != by_kind_.end() ? it->second : 0;
  }
  std::int64_t missed() const { return last_seq_ - received_; }

 private:
  std::map<std::int8_t, int> by_kind_;
  std::int64_t received_ = 0;
  std::int64_t last_seq_ = 0;
};

// A free TCP port on 127.0.0.1 (bound and released; the simulator binds it right after).
int free_tcp_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error("no free TCP port on 127.0.0.1");
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

// A listening TCP socket on `address` ("ADDR:PORT"), close-on-exec until it is handed to the
// ground station. @throws std::runtime_error naming the address.
int listen_on(const std::string& address) {
  boost::asio::ip::tcp::endpoint at;
  try {
    at = web::parse_endpoint(address);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("--http: ") + e.what());
  }
  const bool v6 = at.address().is_v6();
  const int fd = ::socket(v6 ? AF_INET6 : AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int on = 1;
  if (fd < 0 || ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) != 0 ||
      ::bind(fd, at.data(), static_cast<socklen_t>(at.size())) != 0 || ::listen(fd, 128) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("--http " + address + ": " + why);
  }
  return fd;
}

// The address a listening socket is bound to, as a URL.
std::string url_of(int fd) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  boost::asio::ip::tcp::endpoint at;
  std::memcpy(at.data(), &a, std::min<std::size_t>(len, sizeof a));
  const std::string host =
      at.address().is_v6() ? "[" + at.address().to_string() + "]" : at.address().to_string();
  return fmt::format("http://{}:{}/", host, at.port());
}

// The fleet file for the first `agents` of `fleet`, written for aerie-gs (launch points come
// from the arena as in the original file), with the run's roster as its nodes section.
void write_fleet(const std::filesystem::path& file, const FleetConfig& fleet, int agents,
                 const Roster& roster) {
  std::string y = fmt::format(
      "# aerie demo: the first {} agents of {}\ncamera: {{fov_deg: {}, aspect: {}, overlap: "
      "{}}}\nspeed_mps: {}\nacceleration_mps2: {}\naltitude_m: {}\naltitude_step_m: {}\n"
      "agents:\n",
      agents, fleet.source, fleet.params.fov_deg, fleet.params.aspect, fleet.params.overlap,
      fleet.params.kinematics.speed, fleet.params.kinematics.acceleration, fleet.params.altitude_m,
      fleet.params.altitude_step_m);
  for (int i = 0; i < agents; ++i) {
    const FleetAgent& a = fleet.agents[static_cast<std::size_t>(i)];
    y += fmt::format("  - id: {}\n", a.id);
    if (a.altitude_m) y += fmt::format("    altitude_m: {}\n", *a.altitude_m);
    if (a.launch_enu)
      y += fmt::format("    launch: {{east: {}, north: {}}}\n", a.launch_enu->x(),
                       a.launch_enu->y());
  }
  y += "points: {";
  for (std::int8_t c = aerie_msgs::object_color_t::RED; c <= aerie_msgs::object_color_t::ORANGE;
       ++c)
    y += fmt::format("{}{}: {}", c == aerie_msgs::object_color_t::RED ? "" : ", ",
                     PointsTable::key(c), fleet.points.points(c));
  y += "}\n";
  y += roster.yaml();
  write_file_atomically(file, y);
}

int run_processes(const DemoOptions& o, const sim::Scenario& scenario,
                  const std::filesystem::path& scenario_file,
                  const std::filesystem::path& arena_file, const std::filesystem::path& fleet_file,
                  coverage::Arena arena, const FleetConfig& fleet) {
  std::filesystem::create_directories(o.out);
  // The dashboard's socket first, in this host's network namespace; then LCM's namespace.
  int http_fd = -1;
  if (o.http) http_fd = listen_on(*o.http);
  if (o.bus_url.starts_with("udpm://") && o.netns_prefix.empty()) {
    const std::string why = keep_multicast_on_loopback();
    if (!why.empty()) {
      if (http_fd >= 0) ::close(http_fd);
      throw std::runtime_error(why);
    }
  }
  (void)fleet_file;
  const std::filesystem::path bin = std::filesystem::path(AERIE_BIN_DIR);
  // New keys for this run, one private key file per node (each process gets its own only), and
  // their public keys in the fleet file every process reads.
  const std::filesystem::path key_dir = o.out / "keys";
  std::filesystem::create_directories(key_dir);
  std::vector<RosterNode> nodes;
  const auto make_key = [&](std::int32_t id, Role role, const std::string& name) {
    const PrivateKey key = PrivateKey::generate();
    const std::filesystem::path file = key_dir / (name + ".key");
    key.save(file);
    nodes.push_back({id, role, key.public_key()});
    return file;
  };
  const auto gs_key = make_key(aerie_msgs::header_t::GROUND_STATION, Role::kGroundStation, "gs");
  const auto sim_key = make_key(aerie_msgs::header_t::SIMULATOR, Role::kSimulator, "sim");
  const auto operator_key = make_key(aerie_msgs::header_t::OPERATOR, Role::kOperator, "operator");
  std::map<int, std::filesystem::path> agent_keys;
  for (int id = 1; id <= o.agents; ++id)
    agent_keys[id] = make_key(id, Role::kAgent, fmt::format("agent-{}", id));
  const Roster roster(std::move(nodes));
  const std::filesystem::path fleet_used = o.out / "fleet.yaml";
  write_fleet(fleet_used, fleet, o.agents, roster);
  const std::filesystem::path flight_db = o.out / "flight.db";
  remove_database(flight_db);
  // The drop-box semaphore's file: every run's tokens start at 1.
  const std::filesystem::path lease_db = o.out / "semaphore.db";
  remove_database(lease_db);
  std::filesystem::remove(o.out / "events.log");
  const int rtcm_port = free_tcp_port();
  const bool rtcm_v6 = boost::asio::ip::make_address(o.rtcm_address).is_v6();
  const std::string rtcm_host = rtcm_v6 ? "[" + o.rtcm_address + "]" : o.rtcm_address;
  // Each process on its host: with --netns, `ip netns exec PREFIX-HOST` before its command line.
  const std::string ip = o.netns_prefix.empty() ? std::string() : program_on_path("ip");
  const auto on_host = [&](const std::string& host) {
    return o.netns_prefix.empty()
               ? std::vector<std::string>{}
               : std::vector<std::string>{ip, "netns", "exec", o.netns_prefix + "-" + host};
  };
  const std::string seed = std::to_string(scenario.seed);
  const std::string rate = fmt::format("{}", o.rate);

  // The scorer listens on the bus (it publishes nothing) and follows the simulated clock.
  RealtimeExecutor driver;
  // From here on SIGINT, SIGTERM and SIGHUP (Ctrl-C, timeout, systemd, a CI runner, a closed
  // terminal) end the run as its end would: every process stopped in order, the summary written
  // and marked interrupted. They are caught before the first process starts.
  Outcome r;
  boost::asio::signal_set signals(driver.io_context(), SIGINT, SIGTERM, SIGHUP);
  signals.async_wait([&](const boost::system::error_code& ec, int signo) {
    if (ec) return;
    r.interrupted_by = signo;
    driver.stop();
  });
  LcmBus bus(o.bus_url);
  bus.attach(driver);
  std::optional<LcmLogWriter> lcm_log;
  if (o.bus_log) lcm_log.emplace(bus, o.out / "bus.lcmlog", [&driver] { return driver.now(); });
  SimClockExecutor clock(driver, bus, roster);
  sil::BusScorer scorer(bus, arena, fleet.params, fleet.points, sil::box_airspace(scenario));
  std::map<int, std::int8_t> states;
  std::optional<Time> started;
  Subscription status_sub = subscribe<aerie_msgs::agent_status_t>(
      bus, std::string(channels::kAgentStatus),
      [&](const aerie_msgs::agent_status_t& m, std::string_view) {
        states[m.agent_id] = m.mission_state.value;
        if (!started && m.mission_state.value == aerie_msgs::mission_state_t::TAKEOFF)
          started = from_utime(m.header.utime);
      });
  SimEventCounts sim_events;
  Subscription event_sub = subscribe<aerie_msgs::sim_event_t>(
      bus, std::string(channels::kSimEvent),
      [&](const aerie_msgs::sim_event_t& m, std::string_view) { sim_events.add(m); });

  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<ChildProcess>> agents;
  auto sim_proc = launch(std::vector<std::string>{(bin / "aerie-sim").string(),
                                                  "--bus",
                                                  o.bus_url,
                                                  "--scenario",
                                                  scenario_file.string(),
                                                  "--seed",
                                                  seed,
                                                  "--rate",
                                                  rate,
                                                  "--rtcm-port",
                                                  std::to_string(rtcm_port),
                                                  "--rtcm-address",
                                                  o.rtcm_address,
                                                  "--imu-batch",
                                                  "4",
                                                  "--event-log",
                                                  (o.out / "events.log").string(),
                                                  "--key",
                                                  sim_key.string(),
                                                  "--fleet",
                                                  fleet_used.string()},
                         o.out / "aerie-sim.log", on_host("sim"));
  std::vector<std::string> gs_argv = {(bin / "aerie-gs").string(),
                                      "--bus",
                                      o.bus_url,
                                      "--sim-clock",
                                      "--arena",
                                      arena_file.string(),
                                      "--fleet",
                                      fleet_used.string(),
                                      "--key",
                                      gs_key.string(),
                                      "--rtcm-source",
                                      fmt::format("tcp://{}:{}", rtcm_host, rtcm_port),
                                      "--rtcm-no-udp",
                                      "--record",
                                      flight_db.string(),
                                      "--semaphore-db",
                                      lease_db.string()};
  if (o.auto_start) gs_argv.push_back("--auto-start");
  const std::filesystem::path token_file = o.out / "http-token";
  std::filesystem::remove(token_file);
  if (http_fd >= 0) {
    // Only the ground station inherits the listener.
    ::fcntl(http_fd, F_SETFD, 0);
    for (const std::string& a :
         {std::string("--http-fd"), std::to_string(http_fd), std::string("--http-token-file"),
          token_file.string(), std::string("--operator-key"), operator_key.string()})
      gs_argv.push_back(a);
  } else {
    gs_argv.insert(gs_argv.end(), {"--http", "off"});
  }
  auto gs_proc = launch(std::move(gs_argv), o.out / "aerie-gs.log", on_host("gs"));
  if (http_fd >= 0) {
    fmt::print("dashboard: {} (control token in {})\n", url_of(http_fd), token_file.string());
    std::fflush(stdout);
    ::close(http_fd);
  }
  const std::filesystem::path agent_params = o.out / "agent-params.yaml";
  {
    std::ofstream params(agent_params);
    params << "# aerie demo: what it changes from the agents' defaults\npickup:\n  enabled: "
           << (o.pickup ? "true" : "false") << "\n";
  }
  for (int id = 1; id <= o.agents; ++id) {
    agents.push_back(launch(std::vector<std::string>{(bin / "aerie-agent").string(),
                                                     "--id",
                                                     std::to_string(id),
                                                     "--bus",
                                                     o.bus_url,
                                                     "--key",
                                                     agent_keys[id].string(),
                                                     "--fleet",
                                                     fleet_used.string(),
                                                     "--arena",
                                                     arena_file.string(),
                                                     "--rtcm-udp-port",
                                                     "0",
                                                     "--trial-duration",
                                                     fmt::format("{}", agent_trial_s(o)),
                                                     "--scenario",
                                                     scenario_file.string(),
                                                     "--max-passes",
                                                     std::to_string(o.passes),
                                                     "--params",
                                                     agent_params.string()},
                            o.out / fmt::format("aerie-agent-{}.log", id),
                            on_host(fmt::format("mav{}", id))));
  }

  try {
    const coverage::Plan plan =
        coverage::plan_coverage(arena, agent_specs(fleet, arena), fleet.params);
    r.planned_makespan_s = plan.makespan_s;
  } catch (const std::exception&) {
  }
  Time next_progress{};
  const auto wall_limit = std::chrono::duration<double>(o.duration_s / o.rate + 60);
  while (std::chrono::steady_clock::now() - wall_start < wall_limit) {
    driver.run_for(std::chrono::milliseconds(100));
    if (r.interrupted_by) {
      fmt::print(stderr, "aerie demo: {}: stopping every process and writing the summary\n",
                 signal_name(*r.interrupted_by));
      break;
    }
    if (!sim_proc->running()) {
      fmt::print(stderr, "aerie demo: aerie-sim ended early (see {})\n",
                 (o.out / "aerie-sim.log").string());
      break;
    }
    if (!clock.synced()) continue;
    const Time now = clock.now();
    const double t = to_seconds(now - clock.first_time());
    if (o.kill_gs_at_s && !r.killed_at_s && started &&
        now >= *started + from_seconds(*o.kill_gs_at_s)) {
      gs_proc->kill();
      r.killed_at_s = t;
      fmt::print("t={:6.1f} s  ground station killed (SIGKILL)\n", t);
    }
    if (now >= next_progress) {
      std::string line = fmt::format("t={:6.1f} s ", t);
      for (int id = 1; id <= o.agents; ++id)
        line += fmt::format(" {}:{}", id, states.count(id) ? mission::state_name(states[id]) : "-");
      fmt::print("{}\n", line);
      std::fflush(stdout);
      next_progress = now + std::chrono::seconds(30);
    }
    bool all = static_cast<int>(states.size()) >= o.agents;
    for (const auto& [id, st] : states) all = all && st == aerie_msgs::mission_state_t::LANDED;
    if (all) {
      r.all_landed = true;
      break;
    }
    if (t >= o.duration_s) break;
  }
  r.sim_time_s = clock.synced() ? to_seconds(clock.now() - clock.first_time()) : 0.0;
  agents.clear();
  gs_proc.reset();
  sim_proc.reset();  // SIGTERM: it writes its event log
  // The simulator's last events may still be in the socket's buffer.
  driver.run_for(std::chrono::milliseconds(200));
  if (lcm_log) lcm_log->commit();
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.score = scorer.score();
  if (scenario.platform.enabled) r.landing = scorer.landing();
  std::erase_if(r.score.agents, [&](const sil::AgentScore& a) { return a.id > o.agents; });
  r.collisions = sim_events.count(aerie_msgs::sim_event_kind_t::COLLISION);
  r.crashes = sim_events.count(aerie_msgs::sim_event_kind_t::CRASH);
  if (sim_events.missed() > 0) {
    fmt::print(stderr,
               "aerie demo: {} simulator events did not arrive (counted by kind where a "
               "later event of the same kind did)\n",
               sim_events.missed());
  }
  const nlohmann::json summary = summary_json(o, scenario.seed, r);
  write_file_atomically(o.out / "summary.json", summary.dump(2) + "\n");
  print_summary(r);
  fmt::print("wrote {} (logs of every process beside it)\n", (o.out / "summary.json").string());
  const bool reported = write_report(o.out, summary, r.score);
  return reported ? exit_code(r) : 1;
}

}  // namespace

int run_demo(const DemoOptions& options) {
  DemoOptions o = options;
  sim::Scenario scenario;
  coverage::Arena arena;
  FleetConfig fleet;
  const std::filesystem::path scenario_file =
      resolve(o, scenario_path(o.source_dir, o.scenario), "deploy/scenarios/ch3.yaml");
  std::filesystem::path arena_file, fleet_file;
  try {
    scenario = sim::Scenario::load(scenario_file);
    const bool ch1 = scenario.platform.enabled;
    arena_file = resolve(o, o.arena, ch1 ? kCh1Arena : "deploy/arenas/mbzirc_ch3.yaml");
    fleet_file = resolve(o, o.fleet, ch1 ? kCh1Fleet : "deploy/fleets/mbzirc3.yaml");
    arena = coverage::load_arena(arena_file);
    fleet = load_fleet(fleet_file);
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie demo: {}\n", e.what());
    return 2;
  }
  const int have = static_cast<int>(std::min(scenario.mavs.size(), fleet.agents.size()));
  if (o.agents == 0) o.agents = have;
  if (o.agents < 1 || o.agents > have) {
    fmt::print(stderr, "aerie demo: --agents {} is not in 1..{} (MAVs in the scenario and fleet)\n",
               o.agents, have);
    return 2;
  }
  if (!std::isfinite(o.duration_s) || !(o.duration_s > 0) ||
      (o.kill_gs_at_s && !(std::isfinite(*o.kill_gs_at_s) && *o.kill_gs_at_s >= 0)) ||
      !std::isfinite(o.rate) || !(o.rate > 0)) {
    fmt::print(
        stderr,
        "aerie demo: --duration and --rate must be finite and positive, --kill-gs-at finite and "
        ">= 0\n");
    return 2;
  }
  if (o.lockstep && (!o.netns_prefix.empty() || o.rtcm_address != DemoOptions{}.rtcm_address)) {
    fmt::print(stderr,
               "aerie demo: --netns and --rtcm-address are for the multi-process mode, not "
               "--lockstep\n");
    return 2;
  }
  if (o.netns_prefix.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789._-") != std::string::npos) {
    fmt::print(stderr,
               "aerie demo: --netns '{}': a namespace prefix is letters, digits, '.', '_' and "
               "'-'\n",
               o.netns_prefix);
    return 2;
  }
  {
    boost::system::error_code bad;
    boost::asio::ip::make_address(o.rtcm_address, bad);
    if (bad) {
      fmt::print(stderr, "aerie demo: --rtcm-address '{}' is not a numeric IPv4 or IPv6 address\n",
                 o.rtcm_address);
      return 2;
    }
  }
  if (o.lockstep && (o.http || !o.auto_start)) {
    fmt::print(stderr,
               "aerie demo: --http and --no-auto-start are for the multi-process mode, not "
               "--lockstep\n");
    return 2;
  }
  std::vector<sil::Fault> faults;
  try {
    for (const std::string& spec : o.faults) faults.push_back(sil::parse_fault(spec));
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "aerie demo: --fault: {}\n", e.what());
    return 2;
  }
  if (!faults.empty() && !o.lockstep) {
    fmt::print(stderr,
               "aerie demo: --fault is for --lockstep (the multi-process mode has "
               "--kill-gs-at)\n");
    return 2;
  }
  for (const sil::Fault& f : faults) {
    if (f.mav_id && *f.mav_id > o.agents) {
      fmt::print(stderr, "aerie demo: --fault {}: MAV {} is not in 1..{} (--agents)\n",
                 sil::to_spec(f), *f.mav_id, o.agents);
      return 2;
    }
  }
  scenario.mavs.resize(static_cast<std::size_t>(o.agents));
  fleet.agents.resize(static_cast<std::size_t>(o.agents));
  if (o.seed) scenario.seed = *o.seed;
  spdlog::set_level(spdlog::level::warn);
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=info shows the nodes' info lines
  try {
    if (o.lockstep)
      return run_lockstep(o, std::move(scenario), std::move(arena), std::move(fleet),
                          std::move(faults));
    if (arena_file.extension() != ".yaml" && arena_file.extension() != ".yml") {
      fmt::print(stderr, "aerie demo: the agents take their frame from an arena YAML: {}\n",
                 arena_file.string());
      return 2;
    }
    return run_processes(o, scenario, scenario_file, arena_file, fleet_file, std::move(arena),
                         fleet);
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie demo: {}\n", e.what());
    return exit_code_of(e);
  }
}

}  // namespace aerie::cli
