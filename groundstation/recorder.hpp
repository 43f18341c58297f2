// The telemetry recorder: a node that stores every bus message (channel, receive time, the
// simulated time where there is one, the header's utime/sender/seq, the LCM fingerprint and the
// raw bytes) and every ground-station event in a SQLite file, one `flights` row per recording
// session.
//
// Time: every row of a flight is stamped on one clock (RecorderOptions::stamp_clock): messages'
// recv_utime, events' utime and the flight's start and end, so spans, replays and time sliders
// over a flight hold. Beside it, sim_utime holds the simulated time of the row in a simulated
// run (RecorderOptions::sim_time), NULL on a real flight and before the simulated time is known.
//
// Durability: WAL with synchronous=NORMAL; rows go in batched transactions committed every
// `batch_rows` rows or every `batch_period` (an executor timer), whichever comes first. A crash
// (kill -9) loses at most the open batch; the file always opens and passes integrity_check.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/sqlite.hpp"
#include "protocol/time.hpp"

namespace aerie {

// Header fields read from the first bytes of an LCM-encoded Aerie message: after the 8-byte
// fingerprint, big-endian int64 utime [us], int32 sender, int64 seq.
struct RawHeader {
  std::int64_t utime = 0;
  std::int32_t sender = 0;
  std::int64_t seq = 0;
};

// The LCM fingerprint (first 8 bytes, big-endian); nullopt when there are fewer than 8 bytes.
std::optional<std::uint64_t> lcm_fingerprint(std::span<const std::uint8_t> data);

// The header of `data` when its fingerprint is that of an Aerie top-level message type (all of
// which start with header_t) and the bytes are long enough; nullopt otherwise.
std::optional<RawHeader> parse_header(std::span<const std::uint8_t> data);

// An open telemetry database: the schema (version kSchemaVersion, in PRAGMA user_version),
// WAL, and the statements shared by the recorder and the `aerie log` tools. Move-only.
class TelemetryDb {
 public:
  // 1: the first schema; 2: sim_utime on messages and events (NULL in rows of version 1).
  static constexpr int kSchemaVersion = 2;

  enum class Mode { kReadOnly, kReadWrite };

  // Opens (kReadWrite: creates if missing and migrates an empty file to the schema) `file`.
  // @throws std::runtime_error (sqlite::Error) naming the file: cannot open or create it, not a
  // SQLite
  //         database (nothing is written to it then), a schema newer than this program's, or
  //         WAL / synchronous=NORMAL did not take.
  TelemetryDb(const std::filesystem::path& file, Mode mode);

  const std::filesystem::path& file() const { return db_.file(); }
  const sqlite::Database& sql() const { return db_; }
  sqlite::Database& sql() { return db_; }

  // Runs SQL without values. @throws sqlite::Error naming the file and SQLite's reason.
  void exec(std::string_view sql) const { db_.exec(sql); }
  // Prepares a statement. @throws sqlite::Error.
  sqlite::Statement prepare(std::string_view sql) const { return db_.prepare(sql); }
  // Throws "telemetry database 'FILE': WHAT: sqlite's message".
  [[noreturn]] void fail(std::string_view what) const { db_.fail(what); }

  // Read back after opening a writable database: "wal" and 1 (NORMAL).
  std::string journal_mode() const;
  int synchronous() const;
  int user_version() const;

 private:
  sqlite::Database db_;
};

struct RecorderOptions {
  std::filesystem::path database;
  // LCM regular expression of the channels to record.
  std::string pattern = "AERIE_.*";
  // Commit when this many rows are in the open transaction ...
  std::size_t batch_rows = 5000;
  // ... or this long after the previous commit check, whichever comes first.
  Duration batch_period = std::chrono::milliseconds(200);
  // The flights row of this session.
  std::string flight_name = "flight";
  std::string notes;
  // WAL checkpoints (copying committed pages into the main file, with its fsync) run on a
  // background thread with its own connection once the WAL holds this many pages, so the
  // executor never waits for the disk. 0: SQLite's default automatic checkpoints, inline.
  int checkpoint_pages = 4096;
  // The clock of every row's stamp [Unix us] (recv_utime, events.utime, the flight's start and
  // end); the executor's when null. A recorder on a simulated clock that runs before the
  // simulator's first clock message (aerie-gs --sim-clock, whose simulated clock reads 0 until
  // then) gives the host's wall clock here, so every row has a real time on one base.
  // @pre outlives the recorder.
  const Executor* stamp_clock = nullptr;
  // The simulated time stored beside each row (sim_utime): what this returns when the row is
  // stored; NULL when it returns nullopt (not known yet) or when it is unset (a real flight).
  std::function<std::optional<Time>()> sim_time;
};

struct RecorderStats {
  std::uint64_t messages = 0;            // recorded (in the database or in the open batch)
  std::uint64_t events = 0;              // recorded events
  std::uint64_t committed_messages = 0;  // durable (in a committed transaction)
  std::uint64_t committed_events = 0;
  std::uint64_t commits = 0;
  std::uint64_t checkpoints = 0;    // background checkpoints run
  std::uint64_t write_errors = 0;   // database errors met by the subscription or the timer
  std::uint64_t lost_messages = 0;  // in batches rolled back after such an error
};

// Records bus messages and ground-station events into a TelemetryDb, on an executor.
// @pre bus and executor outlive the recorder.
class Recorder {
 public:
  // Opens the database, starts a flights row (committed at once) and subscribes.
  // @throws std::runtime_error as TelemetryDb does; std::invalid_argument on a bad pattern or a
  //         batch_rows of 0 / a batch_period <= 0.
  Recorder(Bus& bus, Executor& executor, RecorderOptions options);
  // Commits the open batch and writes the flight's end time.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Stores one message received now (what the subscription calls; public for feeds that do not
  // come through a Bus), stamped as every row is (see the top). @throws std::runtime_error on a
  // database error.
  void record_message(std::string_view channel, std::span<const std::uint8_t> data);

  // Stores one ground-station event happening now: `agent` is the MAV it concerns (or a fixed
  // header_t id), `kind` a short machine-readable word ("mission_sent", "link_lost"), `text` for
  // people. @throws std::runtime_error on a database error.
  void record_event(std::int32_t agent, std::string_view kind, std::string_view text);

  // Commits the open batch now (no-op if it is empty).
  void flush();

  std::int64_t flight_id() const { return flight_id_; }
  const RecorderStats& stats() const { return stats_; }
  const TelemetryDb& db() const { return db_; }

  // Called after each commit with the stats as they are then (for health reports; the crash
  // test reports committed counts through it).
  std::function<void(const RecorderStats&)> on_commit;

 private:
  void guarded(const std::function<void()>& f);
  void begin_if_needed();
  void row_added();
  void commit();
  // The stamp of a row stored now (on the stamp clock), and its simulated time (nullopt: NULL).
  Time stamp() const;
  std::optional<Time> sim_time() const;

  Executor& executor_;
  RecorderOptions options_;
  TelemetryDb db_;
  std::optional<sqlite::Statement> insert_message_;  // prepared once, re-bound per row
  std::optional<sqlite::Statement> insert_event_;
  std::optional<sqlite::Statement> begin_, commit_;
  std::int64_t flight_id_ = 0;
  bool in_transaction_ = false;
  std::size_t open_rows_ = 0;
  std::uint64_t open_messages_ = 0;
  std::uint64_t open_events_ = 0;
  RecorderStats stats_;
  class Checkpointer;
  std::unique_ptr<Checkpointer> checkpointer_;
  Subscription sub_;
  TimerHandle timer_;
};

}  // namespace aerie
