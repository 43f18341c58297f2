// `aerie replay`: the web dashboard over a recorded flight (web/replay_dashboard.hpp).
//
//   aerie replay FLIGHT.db [--flight N] [--http ADDR:PORT] [--speed S] [--paused]
//                [--duration SECONDS]
//
// Opens the telemetry database read-only (aerie-gs --record, aerie demo's OUT/flight.db), reads
// the flight (default: the newest in the file) into a LoggedFleet, prints
// `aerie replay: dashboard on http://ADDR:PORT/ replaying flight N of FILE (S s)` and serves
// until SIGINT or SIGTERM, or for --duration seconds. Nothing is published on any bus.
//
// Exit codes: 0 done; 1 the address cannot be bound; 2 bad input (no such file, not a telemetry
// database, an unknown flight, an empty file, a bad address or speed).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace aerie::cli {

struct ReplayOptions {
  std::filesystem::path db;
  std::optional<std::int64_t> flight;
  std::string http = "127.0.0.1:8080";
  double speed = 1.0;
  bool paused = false;
  std::optional<double> duration_s;
};

// Adds the `replay` subcommand, filling `options`.
CLI::App* add_replay_command(CLI::App& app, ReplayOptions& options);

// Runs it; returns the exit code.
int run_replay(const ReplayOptions& options);

}  // namespace aerie::cli
