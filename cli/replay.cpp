#include "cli/replay.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <boost/asio/signal_set.hpp>
#include <csignal>

#include "groundstation/flight_log.hpp"
#include "groundstation/logged_fleet.hpp"
#include "protocol/command_line.hpp"
#include "protocol/exit_codes.hpp"
#include "protocol/realtime_executor.hpp"
#include "web/replay_dashboard.hpp"

namespace aerie::cli {

CLI::App* add_replay_command(CLI::App& app, ReplayOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "serve the web dashboard over a recorded flight: play, pause, speed and a time slider");
  cmd->add_option("DB", o.db, "telemetry database (aerie-gs --record, aerie demo's flight.db)")
      ->required();
  cmd->add_option("--flight", o.flight, "flight id (default: the newest in the file)");
  cmd->add_option("--http", o.http, "serve on ADDR:PORT (numeric; [IPv6]; port 0: any free one)")
      ->capture_default_str();
  cmd->add_option("--speed", o.speed, "time scale at the start: 2 plays twice as fast")
      ->check(kFinitePositive)
      ->capture_default_str();
  cmd->add_flag("--paused", o.paused, "start paused at the flight's start");
  cmd->add_option("--duration", o.duration_s, "serve this many seconds, then exit")
      ->check(kFinitePositive);
  return cmd;
}

int run_replay(const ReplayOptions& o) {
  std::optional<TelemetryDb> db;
  std::optional<LoggedFleet> fleet;
  web::ReplayDashboardOptions d;
  try {
    db.emplace(open_log(o.db));
    std::int64_t id = 0;
    if (o.flight) {
      id = *o.flight;
    } else {
      const std::vector<FlightInfo> flights = list_flights(*db);
      if (flights.empty()) throw InputError("'" + o.db.string() + "' holds no flight");
      id = flights.back().id;
    }
    fleet.emplace(*db, LoggedFleetOptions{.flight = id});
    try {
      d.listen.endpoint = web::parse_endpoint(o.http);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--http: ") + e.what());
    }
    if (!(o.speed > 0 && o.speed <= web::ReplayDashboard::kMaxSpeed))
      throw InputError(
          fmt::format("--speed: {} is not in (0, {}]", o.speed, web::ReplayDashboard::kMaxSpeed));
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie replay: {}\n", e.what());
    return kExitBadInput;
  }
  d.speed = o.speed;
  d.playing = !o.paused;
  d.source = o.db.filename().string();
  RealtimeExecutor io;
  std::unique_ptr<web::ReplayDashboard> dashboard;
  try {
    dashboard = std::make_unique<web::ReplayDashboard>(*fleet, io, d);
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie replay: {}\n", e.what());
    return kExitFailure;
  }
  const auto at = dashboard->local_endpoint();
  const std::string host =
      at.address().is_v6() ? "[" + at.address().to_string() + "]" : at.address().to_string();
  const LoggedFleetStats& stats = fleet->stats();
  fmt::print(
      "aerie replay: dashboard on http://{}:{}/ replaying flight {} of {} ({:.1f} s; {} "
      "rows read in {:.0f} ms, {} skipped)\n",
      host, at.port(), fleet->info().id, o.db.string(), to_seconds(fleet->end() - fleet->start()),
      stats.rows, stats.index_ms, stats.skipped);
  std::fflush(stdout);
  boost::asio::signal_set signals(io.io_context(), SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  TimerHandle stop;
  if (o.duration_s) stop = io.after(from_seconds(*o.duration_s), [&] { io.stop(); });
  io.run();
  return 0;
}

}  // namespace aerie::cli
