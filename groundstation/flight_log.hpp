// Reading a telemetry database back (what `aerie log` does): list the flights, summarise one,
// export it as an LCM log file, replay it onto a bus with its original timing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "groundstation/recorder.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"

namespace aerie {

struct FlightInfo {
  std::int64_t id = 0;
  std::string name;
  std::string notes;
  std::int64_t start_utime = 0;
  std::optional<std::int64_t> end_utime;  // unset when the recorder did not stop cleanly
  std::int64_t last_utime = 0;            // end_utime, else the last message or event
  std::uint64_t messages = 0;
  std::uint64_t events = 0;
};

struct ChannelCount {
  std::string name;  // channel, or sender id as text
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::int64_t first_utime = 0;  // receive times [us]
  std::int64_t last_utime = 0;
  double rate_hz() const;  // messages / span (0 when fewer than two messages)
};

struct EventRow {
  std::int64_t utime = 0;
  std::int32_t agent = 0;
  std::string kind;
  std::string text;
};

struct FlightSummary {
  std::vector<FlightInfo> flights;  // the flights summarised
  std::vector<ChannelCount> channels;
  std::vector<ChannelCount> senders;  // "none" for messages without a header
  std::vector<EventRow> events;
  std::uint64_t messages = 0;
  std::int64_t first_utime = 0;  // receive times [us] (the flight log's one time base)
  std::int64_t last_utime = 0;
  // The simulated times of the messages that have one (sim_utime) [us]; unset when none has.
  std::optional<std::int64_t> first_sim_utime;
  std::optional<std::int64_t> last_sim_utime;
};

// Opens `file` read-only. @throws std::runtime_error naming the file (missing, not a telemetry
// database, newer schema).
TelemetryDb open_log(const std::filesystem::path& file);

std::vector<FlightInfo> list_flights(const TelemetryDb& db);
// @throws std::runtime_error "no flight ID in FILE" for an unknown id.
FlightInfo flight(const TelemetryDb& db, std::int64_t id);
// One flight, or all of them when `id` is unset.
FlightSummary summarize(const TelemetryDb& db, std::optional<std::int64_t> id);

// Writes the flight's messages, in receive order with their receive times, to an LCM log file
// (LCM's eventlog format: lcm-logplayer, lcm-spy, the LCM log readers) through an AtomicFile
// (protocol/atomic_file.hpp), so OUT is never half-written. Returns the number of messages.
// @throws std::runtime_error for an unknown flight (nothing written) or a write error.
std::uint64_t export_lcm_log(const TelemetryDb& db, std::int64_t id,
                             const std::filesystem::path& out);

struct ReplayOptions {
  std::int64_t flight = 0;
  double speed = 1.0;  // 2: twice as fast; must be > 0
};

// Publishes a flight's messages on a bus with their original receive-time spacing divided by
// `speed`, one executor timer at a time (no sleeps). `on_done` runs after the last message.
// @pre db, bus and executor outlive the replayer.
class LogReplayer {
 public:
  // @throws std::runtime_error for an unknown flight, std::invalid_argument for speed <= 0.
  LogReplayer(const TelemetryDb& db, Bus& bus, Executor& executor, ReplayOptions options,
              std::function<void()> on_done = {});
  ~LogReplayer();
  LogReplayer(const LogReplayer&) = delete;
  LogReplayer& operator=(const LogReplayer&) = delete;

  std::uint64_t published() const { return published_; }
  std::uint64_t refused() const { return refused_; }
  bool done() const { return done_; }

 private:
  void step();

  const TelemetryDb& db_;
  Bus& bus_;
  Executor& executor_;
  ReplayOptions options_;
  std::function<void()> on_done_;
  std::optional<sqlite::Statement> cursor_;
  bool have_row_ = false;
  std::int64_t first_recv_ = 0;
  Time start_;
  std::uint64_t published_ = 0;
  std::uint64_t refused_ = 0;
  bool done_ = false;
  TimerHandle timer_;
};

}  // namespace aerie
