#include "groundstation/recorder.hpp"

#include <spdlog/spdlog.h>
#include <sqlite3.h>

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
  data BLOB NOT NULL);
CREATE INDEX messages_time ON messages(flight, recv_utime);
CREATE INDEX messages_sender ON messages(sender, utime);
CREATE TABLE events(
  id INTEGER PRIMARY KEY,
  flight INTEGER NOT NULL REFERENCES flights(id),
  utime INTEGER NOT NULL,
  agent INTEGER NOT NULL,
  kind TEXT NOT NULL,
  text TEXT NOT NULL);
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

int pragma_int(const TelemetryDb& db, const char* sql) {
  sqlite3_stmt* s = db.prepare(sql);
  const int rc = sqlite3_step(s);
  const int v = rc == SQLITE_ROW ? sqlite3_column_int(s, 0) : 0;
  sqlite3_finalize(s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) db.fail(sql);
  return v;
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

TelemetryDb::TelemetryDb(const std::filesystem::path& file, Mode mode) : file_(file) {
  const int flags = mode == Mode::kReadOnly
                        ? SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX
                        : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(file.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("telemetry database '" + file.string() + "': cannot open: " + why);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, 2000);
    // Reading first: a file that is not a database fails here, before anything is written.
    if (sqlite3_exec(db_, "SELECT 1 FROM sqlite_master LIMIT 1", nullptr, nullptr, nullptr) !=
        SQLITE_OK) {
      throw std::runtime_error(
          "telemetry database '" + file.string() +
          "': not a database (corrupt, or not a SQLite file): " + sqlite3_errmsg(db_));
    }
    const int version = pragma_int(*this, "PRAGMA user_version");
    const int app = pragma_int(*this, "PRAGMA application_id");
    const int tables = pragma_int(*this, "SELECT count(*) FROM sqlite_master");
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
    {
      const std::string jm = journal_mode();
      if (jm != "wal") {
        exec("PRAGMA journal_mode=WAL");
        if (journal_mode() != "wal") fail("journal_mode is '" + journal_mode() + "', not 'wal'");
      }
    }
    exec("PRAGMA synchronous=NORMAL");
    if (synchronous() != 1) fail("PRAGMA synchronous=NORMAL did not take");
    exec("PRAGMA cache_size=-65536");  // 64 MiB: the indexes' hot pages stay in memory
    if (version < kSchemaVersion) {
      exec("BEGIN IMMEDIATE");
      try {
        // Version 0 -> 1: the whole schema. Later versions add their steps here.
        exec(kSchema);
        exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
        exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
        exec("COMMIT");
      } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

TelemetryDb::~TelemetryDb() {
  if (db_ != nullptr) sqlite3_close(db_);
}

void TelemetryDb::fail(std::string_view what) const {
  std::string msg = "telemetry database '" + file_.string() + "': " + std::string(what);
  if (db_ != nullptr && sqlite3_errcode(db_) != SQLITE_OK) {
    msg += ": ";
    msg += sqlite3_errmsg(db_);
  }
  throw std::runtime_error(msg);
}

void TelemetryDb::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err != nullptr ? err : "error";
    sqlite3_free(err);
    throw std::runtime_error("telemetry database '" + file_.string() + "': " + why);
  }
}

sqlite3_stmt* TelemetryDb::prepare(const char* sql) const {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK) {
    fail(std::string("prepare ") + sql);
  }
  return s;
}

std::string TelemetryDb::journal_mode() const {
  sqlite3_stmt* s = prepare("PRAGMA journal_mode");
  std::string mode;
  if (sqlite3_step(s) == SQLITE_ROW) {
    mode = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  }
  sqlite3_finalize(s);
  return mode;
}

int TelemetryDb::synchronous() const { return pragma_int(*this, "PRAGMA synchronous"); }
int TelemetryDb::user_version() const { return pragma_int(*this, "PRAGMA user_version"); }

// --- Recorder ---

// Runs WAL checkpoints on a thread of its own with a second connection, when the writer's WAL
// hook says the log has grown past the threshold (it waits on a condition variable, never on a
// clock). PASSIVE checkpoints never block the writer.
class Recorder::Checkpointer {
 public:
  Checkpointer(const std::filesystem::path& file, int pages) : pages_(pages) {
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) !=
        SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db_);
      sqlite3_close(db_);
      throw std::runtime_error("telemetry database '" + file.string() +
                               "': cannot open the checkpoint connection: " + why);
    }
    sqlite3_exec(db_, "PRAGMA wal_autocheckpoint=0", nullptr, nullptr, nullptr);
    thread_ = std::thread([this] { run(); });
  }
  ~Checkpointer() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_one();
    thread_.join();
    sqlite3_close(db_);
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
  void run() {
    std::unique_lock lock(mutex_);
    while (true) {
      cv_.wait(lock, [this] { return stop_ || wanted_; });
      if (stop_) return;
      wanted_ = false;
      lock.unlock();
      int log = 0, ckpt = 0;
      const int rc =
          sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, &log, &ckpt);
      if (rc != SQLITE_OK && rc != SQLITE_BUSY) {
        spdlog::warn("telemetry checkpoint failed: {}", sqlite3_errmsg(db_));
      }
      ++done_;
      lock.lock();
    }
  }

  sqlite3* db_ = nullptr;
  int pages_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool wanted_ = false;
  std::atomic<std::uint64_t> done_{0};
  std::thread thread_;
};

Recorder::Recorder(Bus& bus, Executor& executor, RecorderOptions options)
    : executor_(executor),
      options_(std::move(options)),
      db_(options_.database, TelemetryDb::Mode::kReadWrite) {
  if (options_.batch_rows == 0) throw std::invalid_argument("recorder: batch_rows must be > 0");
  if (options_.batch_period <= Duration::zero()) {
    throw std::invalid_argument("recorder: batch_period must be > 0");
  }
  try {
    {
      sqlite3_stmt* s =
          db_.prepare("INSERT INTO flights(name, notes, start_utime) VALUES (?1, ?2, ?3)");
      sqlite3_bind_text(s, 1, options_.flight_name.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_text(s, 2, options_.notes.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_int64(s, 3, to_utime(executor_.now()));
      const int rc = sqlite3_step(s);
      sqlite3_finalize(s);
      if (rc != SQLITE_DONE) db_.fail("cannot start a flight");
      flight_id_ = sqlite3_last_insert_rowid(db_.handle());
    }
    insert_message_ = db_.prepare(
        "INSERT INTO messages(flight, recv_utime, channel, utime, sender, seq, fingerprint, data) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    insert_event_ = db_.prepare(
        "INSERT INTO events(flight, utime, agent, kind, text) VALUES (?1, ?2, ?3, ?4, ?5)");
    if (options_.checkpoint_pages > 0) {
      db_.exec("PRAGMA wal_autocheckpoint=0");
      checkpointer_ = std::make_unique<Checkpointer>(db_.file(), options_.checkpoint_pages);
      sqlite3_wal_hook(
          db_.handle(),
          [](void* self, sqlite3*, const char*, int frames) {
            static_cast<Checkpointer*>(self)->wal_grew(frames);
            return SQLITE_OK;
          },
          checkpointer_.get());
    }
    sqlite3_bind_int64(insert_message_, 1, flight_id_);
    sqlite3_bind_int64(insert_event_, 1, flight_id_);
    // A database error (disk full, I/O error) must not stop the ground station: the handlers
    // count it, log it (the first and every 1000th), drop the open batch and carry on.
    sub_ = bus.subscribe(options_.pattern, [this](const BusMessage& m) {
      guarded([&] { record_message(m.channel, m.data, executor_.now()); });
    });
    timer_ = executor_.every(options_.batch_period, [this] { guarded([this] { flush(); }); });
  } catch (...) {
    sqlite3_finalize(insert_message_);
    sqlite3_finalize(insert_event_);
    throw;
  }
  spdlog::info("recording {} into {} (flight {})", options_.pattern, db_.file().string(),
               flight_id_);
}

Recorder::~Recorder() {
  timer_.reset();
  sub_.reset();
  try {
    flush();
    sqlite3_stmt* s = db_.prepare("UPDATE flights SET end_utime = ?2 WHERE id = ?1");
    sqlite3_bind_int64(s, 1, flight_id_);
    sqlite3_bind_int64(s, 2, to_utime(executor_.now()));
    sqlite3_step(s);
    sqlite3_finalize(s);
  } catch (const std::exception& e) {
    spdlog::error("recorder: {}", e.what());
  }
  sqlite3_wal_hook(db_.handle(), nullptr, nullptr);
  checkpointer_.reset();
  sqlite3_finalize(insert_message_);
  sqlite3_finalize(insert_event_);
}

void Recorder::guarded(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    if (stats_.write_errors++ % 1000 == 0) {
      spdlog::error("recorder: {} ({} errors so far)", e.what(), stats_.write_errors);
    }
    if (in_transaction_) {
      sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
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
  db_.exec("BEGIN");
  in_transaction_ = true;
}

void Recorder::row_added() {
  ++open_rows_;
  if (open_rows_ >= options_.batch_rows) commit();
}

void Recorder::record_message(std::string_view channel, std::span<const std::uint8_t> data,
                              Time received) {
  begin_if_needed();
  sqlite3_stmt* s = insert_message_;
  sqlite3_bind_int64(s, 2, to_utime(received));
  sqlite3_bind_text(s, 3, channel.data(), static_cast<int>(channel.size()), SQLITE_STATIC);
  if (const auto h = parse_header(data)) {
    sqlite3_bind_int64(s, 4, h->utime);
    sqlite3_bind_int(s, 5, h->sender);
    sqlite3_bind_int64(s, 6, h->seq);
  } else {
    sqlite3_bind_null(s, 4);
    sqlite3_bind_null(s, 5);
    sqlite3_bind_null(s, 6);
  }
  if (const auto f = lcm_fingerprint(data)) {
    sqlite3_bind_int64(s, 7, static_cast<std::int64_t>(*f));
  } else {
    sqlite3_bind_null(s, 7);
  }
  sqlite3_bind_blob(s, 8, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) db_.fail("cannot store a message on " + std::string(channel));
  ++stats_.messages;
  ++open_messages_;
  row_added();
}

void Recorder::record_event(Time time, std::int32_t agent, std::string_view kind,
                            std::string_view text) {
  begin_if_needed();
  sqlite3_stmt* s = insert_event_;
  sqlite3_bind_int64(s, 2, to_utime(time));
  sqlite3_bind_int(s, 3, agent);
  sqlite3_bind_text(s, 4, kind.data(), static_cast<int>(kind.size()), SQLITE_STATIC);
  sqlite3_bind_text(s, 5, text.data(), static_cast<int>(text.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) db_.fail("cannot store an event");
  ++stats_.events;
  ++open_events_;
  row_added();
}

void Recorder::flush() {
  if (in_transaction_) commit();
}

void Recorder::commit() {
  db_.exec("COMMIT");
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
