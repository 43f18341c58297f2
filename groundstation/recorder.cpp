#include "groundstation/recorder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "aerie_msgs/all_types.hpp"

namespace aerie {

namespace {

// PRAGMA application_id of a telemetry database ("AERT"): tells it from other SQLite files.
constexpr int kApplicationId = 0x41455254;

constexpr const char* kSchema = R"sql(
CREATE TABLE flights(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  notes TEXT NOT NULL DEFAULT '',
  start_utime INTEGER NOT NULL,
  end_utime INTEGER);
CREATE TABLE messages(
  id INTEGER PRIMARY KEY,
  flight INTEGER NOT NULL REFERENCES flights(id),
  recv_utime INTEGER NOT NULL,
  channel TEXT NOT NULL,
  utime INTEGER,
  sender INTEGER,
  seq INTEGER,
  fingerprint INTEGER,
  data BLOB NOT NULL,
  sim_utime INTEGER);
CREATE INDEX messages_time ON messages(flight, recv_utime);
CREATE INDEX messages_sender ON messages(sender, utime);
CREATE TABLE events(
  id INTEGER PRIMARY KEY,
  flight INTEGER NOT NULL REFERENCES flights(id),
  utime INTEGER NOT NULL,
  agent INTEGER NOT NULL,
  kind TEXT NOT NULL,
  text TEXT NOT NULL,
  sim_utime INTEGER);
CREATE INDEX events_time ON events(flight, utime);
CREATE INDEX events_agent ON events(agent, utime);
)sql";

template <class T>
concept TopLevel = requires(T m) {
  { m.header } -> std::convertible_to<aerie_msgs::header_t>;
};

template <class... Ts>
std::vector<std::uint64_t> header_fingerprints(std::tuple<Ts...>*) {
  std::vector<std::uint64_t> out;
  (
      [&] {
        if constexpr (TopLevel<Ts>) out.push_back(static_cast<std::uint64_t>(Ts::getHash()));
      }(),
      ...);
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<std::uint64_t>& known_fingerprints() {
  static const std::vector<std::uint64_t> f =
      header_fingerprints(static_cast<aerie_msgs::AllTypes*>(nullptr));
  return f;
}

std::uint64_t be64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return v;
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

}  // namespace

std::optional<std::uint64_t> lcm_fingerprint(std::span<const std::uint8_t> data) {
  if (data.size() < 8) return std::nullopt;
  return be64(data.data());
}

std::optional<RawHeader> parse_header(std::span<const std::uint8_t> data) {
  if (data.size() < 8 + 8 + 4 + 8) return std::nullopt;
  const auto& known = known_fingerprints();
  if (!std::binary_search(known.begin(), known.end(), be64(data.data()))) return std::nullopt;
  const std::uint8_t* p = data.data() + 8;
  return RawHeader{static_cast<std::int64_t>(be64(p)), static_cast<std::int32_t>(be32(p + 8)),
                   static_cast<std::int64_t>(be64(p + 12))};
}

// --- TelemetryDb -------------------------------------------------------------------------------

TelemetryDb::TelemetryDb(const std::filesystem::path& file, Mode mode)
    : db_(file,
          mode == Mode::kReadOnly ? sqlite::OpenMode::kReadOnly
                                  : sqlite::OpenMode::kReadWriteCreate,
          "telemetry database") {
  db_.busy_timeout(std::chrono::milliseconds(2000));
  // Reading first: a file that is not a database fails here, before anything is written.
  try {
    db_.exec("SELECT 1 FROM sqlite_master LIMIT 1");
  } catch (const sqlite::Error& e) {
    throw sqlite::Error("telemetry database '" + file.string() +
                            "': not a database (corrupt, or not a SQLite file): " + e.reason(),
                        e.code(), e.reason());
  }
  const std::int64_t version = db_.query_int("PRAGMA user_version");
  const std::int64_t app = db_.query_int("PRAGMA application_id");
  const std::int64_t tables = db_.query_int("SELECT count(*) FROM sqlite_master");
  const bool empty = version == 0 && app == 0 && tables == 0;
  if (!empty && app != kApplicationId) {
    throw std::runtime_error("telemetry database '" + file.string() +
                             "': not a telemetry database (another program's SQLite file)");
  }
  if (version > kSchemaVersion) {
    throw std::runtime_error("telemetry database '" + file.string() + "': schema version " +
                             std::to_string(version) + " is newer than this program's (" +
                             std::to_string(kSchemaVersion) + "); use a newer aerie");
  }
  if (mode == Mode::kReadOnly) {
    if (empty) {
      throw std::runtime_error("telemetry database '" + file.string() +
                               "': empty (nothing was ever recorded in it)");
    }
    return;
  }
  if (journal_mode() != "wal") {
    const std::string jm = db_.query_text("PRAGMA journal_mode=WAL");
    if (jm != "wal") db_.fail("journal_mode is '" + jm + "', not 'wal'");
  }
  db_.exec("PRAGMA synchronous=NORMAL");
  if (synchronous() != 1) db_.fail("PRAGMA synchronous=NORMAL did not take");
  db_.exec("PRAGMA cache_size=-65536");  // 64 MiB: the indexes' hot pages stay in memory
  if (version < kSchemaVersion) {
    sqlite::Transaction t(db_);
    // Version 0: the whole schema; 1 -> 2: the simulated time beside each row. PRAGMA takes no
    // bound values; both numbers are this program's constants.
    if (version == 0) {
      db_.exec(kSchema);
    } else {
      db_.exec("ALTER TABLE messages ADD COLUMN sim_utime INTEGER");
      db_.exec("ALTER TABLE events ADD COLUMN sim_utime INTEGER");
    }
    db_.exec("PRAGMA application_id=" + std::to_string(kApplicationId));
    db_.exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
    t.commit();
  }
}

std::string TelemetryDb::journal_mode() const { return db_.query_text("PRAGMA journal_mode"); }

int TelemetryDb::synchronous() const {
  return static_cast<int>(db_.query_int("PRAGMA synchronous"));
}

int TelemetryDb::user_version() const {
  return static_cast<int>(db_.query_int("PRAGMA user_version"));
}

// --- Recorder ---

// Runs WAL checkpoints on a thread of its own with a second connection, when the writer's WAL
// hook says the log has grown past the threshold (it waits on a condition variable, never on a
// clock). PASSIVE checkpoints never block the writer.
class Recorder::Checkpointer {
 public:
  Checkpointer(const std::filesystem::path& file, int pages)
      : db_(open(file)), pages_(pages), thread_([this] { run(); }) {}
  ~Checkpointer() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  // From the writer's WAL hook, after each commit.
  void wal_grew(int frames) {
    if (frames < pages_) return;
    {
      std::lock_guard lock(mutex_);
      wanted_ = true;
    }
    cv_.notify_one();
  }
  std::uint64_t done() const { return done_.load(); }

 private:
  static sqlite::Database open(const std::filesystem::path& file) {
    try {
      sqlite::Database db(file, sqlite::OpenMode::kReadWrite, "telemetry database");
      db.exec("PRAGMA wal_autocheckpoint=0");
      return db;
    } catch (const sqlite::Error& e) {
      throw sqlite::Error(std::string(e.what()) + " (the checkpoint connection)", e.code(),
                          e.reason());
    }
  }

  void run() {
    std::unique_lock lock(mutex_);
    while (true) {
      cv_.wait(lock, [this] { return stop_ || wanted_; });
      if (stop_) return;
      wanted_ = false;
      lock.unlock();
      try {
        db_.checkpoint_passive();  // false (busy): the next commit asks again
      } catch (const std::exception& e) {
        spdlog::warn("telemetry checkpoint failed: {}", e.what());
      }
      ++done_;
      lock.lock();
    }
  }

  sqlite::Database db_;
  int pages_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool wanted_ = false;
  std::atomic<std::uint64_t> done_{0};
  std::thread thread_;  // last: starts once everything above is in place
};

Recorder::Recorder(Bus& bus, Executor& executor, RecorderOptions options)
    : executor_(executor),
      options_(std::move(options)),
      db_(options_.database, TelemetryDb::Mode::kReadWrite) {
  if (options_.batch_rows == 0) throw std::invalid_argument("recorder: batch_rows must be > 0");
  if (options_.batch_period <= Duration::zero()) {
    throw std::invalid_argument("recorder: batch_period must be > 0");
  }
  {
    sqlite::Statement s =
        db_.prepare("INSERT INTO flights(name, notes, start_utime) VALUES (?1, ?2, ?3)");
    s.bind(1, options_.flight_name).bind(2, options_.notes).bind(3, to_utime(stamp()));
    s.run();
    flight_id_ = db_.sql().last_insert_rowid();
  }
  insert_message_ = db_.prepare(
      "INSERT INTO messages(flight, recv_utime, channel, utime, sender, seq, fingerprint, data, "
      "sim_utime) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  insert_event_ = db_.prepare(
      "INSERT INTO events(flight, utime, agent, kind, text, sim_utime) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  begin_ = db_.prepare("BEGIN");
  commit_ = db_.prepare("COMMIT");
  if (options_.checkpoint_pages > 0) {
    db_.exec("PRAGMA wal_autocheckpoint=0");
    checkpointer_ = std::make_unique<Checkpointer>(db_.file(), options_.checkpoint_pages);
    db_.sql().on_wal_commit([c = checkpointer_.get()](int frames) { c->wal_grew(frames); });
  }
  insert_message_->bind(1, flight_id_);
  insert_event_->bind(1, flight_id_);
  // A database error (disk full, I/O error) must not stop the ground station: the handlers
  // count it, log it (the first and every 1000th), drop the open batch and carry on.
  sub_ = bus.subscribe(options_.pattern, [this](const BusMessage& m) {
    guarded([&] { record_message(m.channel, m.data); });
  });
  timer_ = executor_.every(options_.batch_period, [this] { guarded([this] { flush(); }); });
  spdlog::info("recording {} into {} (flight {})", options_.pattern, db_.file().string(),
               flight_id_);
}

Recorder::~Recorder() {
  timer_.reset();
  sub_.reset();
  try {
    flush();
    db_.prepare("UPDATE flights SET end_utime = ?2 WHERE id = ?1")
        .bind(1, flight_id_)
        .bind(2, to_utime(stamp()))
        .run();
  } catch (const std::exception& e) {
    spdlog::error("recorder: {}", e.what());
  }
  db_.sql().on_wal_commit({});
  checkpointer_.reset();
}

void Recorder::guarded(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    if (stats_.write_errors++ % 1000 == 0) {
      spdlog::error("recorder: {} ({} errors so far)", e.what(), stats_.write_errors);
    }
    if (in_transaction_) {
      db_.sql().rollback_quietly();
      in_transaction_ = false;
      stats_.lost_messages += open_messages_;
      stats_.messages -= open_messages_;
      stats_.events -= open_events_;
      open_rows_ = 0;
      open_messages_ = 0;
      open_events_ = 0;
    }
  }
}

void Recorder::begin_if_needed() {
  if (in_transaction_) return;
  begin_->run();
  in_transaction_ = true;
}

void Recorder::row_added() {
  ++open_rows_;
  if (open_rows_ >= options_.batch_rows) commit();
}

Time Recorder::stamp() const {
  return options_.stamp_clock != nullptr ? options_.stamp_clock->now() : executor_.now();
}

std::optional<Time> Recorder::sim_time() const {
  return options_.sim_time ? options_.sim_time() : std::nullopt;
}

void Recorder::record_message(std::string_view channel, std::span<const std::uint8_t> data) {
  begin_if_needed();
  sqlite::Statement& s = *insert_message_;
  s.bind(2, to_utime(stamp()));
  s.bind_static(3, channel);
  if (const auto h = parse_header(data)) {
    s.bind(4, h->utime).bind(5, h->sender).bind(6, h->seq);
  } else {
    s.bind_null(4).bind_null(5).bind_null(6);
  }
  if (const auto f = lcm_fingerprint(data)) {
    s.bind(7, static_cast<std::int64_t>(*f));
  } else {
    s.bind_null(7);
  }
  s.bind_blob_static(8, data);
  if (const auto t = sim_time()) {
    s.bind(9, to_utime(*t));
  } else {
    s.bind_null(9);
  }
  try {
    s.run();
  } catch (const sqlite::Error& e) {
    throw sqlite::Error(std::string(e.what()) + " (a message on " + std::string(channel) + ")",
                        e.code(), e.reason());
  }
  ++stats_.messages;
  ++open_messages_;
  row_added();
}

void Recorder::record_event(std::int32_t agent, std::string_view kind, std::string_view text) {
  begin_if_needed();
  sqlite::Statement& s = *insert_event_;
  s.bind(2, to_utime(stamp())).bind(3, agent).bind_static(4, kind).bind_static(5, text);
  if (const auto t = sim_time()) {
    s.bind(6, to_utime(*t));
  } else {
    s.bind_null(6);
  }
  s.run();
  ++stats_.events;
  ++open_events_;
  row_added();
}

void Recorder::flush() {
  if (in_transaction_) commit();
}

void Recorder::commit() {
  commit_->run();
  in_transaction_ = false;
  open_rows_ = 0;
  stats_.committed_messages += open_messages_;
  stats_.committed_events += open_events_;
  open_messages_ = 0;
  open_events_ = 0;
  ++stats_.commits;
  if (checkpointer_) stats_.checkpoints = checkpointer_->done();
  if (on_commit) on_commit(stats_);
}

}  // namespace aerie
