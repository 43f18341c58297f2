#include "semaphore/lease_store.hpp"

#include <sqlite3.h>

#include <stdexcept>

namespace aerie {

namespace {

constexpr int kSchemaVersion = 1;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value INTEGER NOT NULL);
INSERT OR IGNORE INTO meta(key, value) VALUES ('last_token', 0);
CREATE TABLE IF NOT EXISTS grants(
  token INTEGER PRIMARY KEY,
  agent_id INTEGER NOT NULL,
  request_id INTEGER NOT NULL,
  granted_utime INTEGER NOT NULL,
  expiry_utime INTEGER NOT NULL,
  ended_utime INTEGER,
  end_reason TEXT);
CREATE UNIQUE INDEX IF NOT EXISTS grants_one_open ON grants(ended_utime IS NULL)
  WHERE ended_utime IS NULL;
CREATE TABLE IF NOT EXISTS queue(
  position INTEGER PRIMARY KEY AUTOINCREMENT,
  agent_id INTEGER NOT NULL UNIQUE,
  request_id INTEGER NOT NULL,
  enqueued_utime INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS agents(agent_id INTEGER PRIMARY KEY, last_request_id INTEGER NOT NULL);
)sql";

GrantRecord read_grant(sqlite3_stmt* s) {
  GrantRecord g;
  g.lease.token = sqlite3_column_int64(s, 0);
  g.lease.agent_id = sqlite3_column_int(s, 1);
  g.lease.request_id = sqlite3_column_int64(s, 2);
  g.lease.granted = from_utime(sqlite3_column_int64(s, 3));
  g.lease.expiry = from_utime(sqlite3_column_int64(s, 4));
  if (sqlite3_column_type(s, 5) != SQLITE_NULL) g.ended = from_utime(sqlite3_column_int64(s, 5));
  if (const unsigned char* r = sqlite3_column_text(s, 6))
    g.end_reason = reinterpret_cast<const char*>(r);
  return g;
}

}  // namespace

// A cached prepared statement in use: binds, steps, and resets when it goes out of scope.
class LeaseStore::Stmt {
 public:
  Stmt(const LeaseStore& store, const char* sql) : store_(store), s_(store.prepare(sql)) {}
  ~Stmt() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, std::int64_t v) {
    if (sqlite3_bind_int64(s_, i, v) != SQLITE_OK) store_.fail("bind");
    return *this;
  }
  Stmt& bind(int i, std::string_view v) {
    if (sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) !=
        SQLITE_OK) {
      store_.fail("bind");
    }
    return *this;
  }
  // True while there is a row to read.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    store_.fail(sqlite3_sql(s_));
  }
  void run() {
    while (step()) {
    }
  }
  sqlite3_stmt* get() const { return s_; }

 private:
  const LeaseStore& store_;
  sqlite3_stmt* s_;
};

LeaseStore::LeaseStore(const std::filesystem::path& file) : file_(file) {
  const int rc =
      sqlite3_open_v2(file.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("semaphore database '" + file.string() + "': cannot open: " + why);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    // Exclusive locking: the first write takes the lock and keeps it until close, so a second
    // server on the same file fails here. WAL without shared memory then, which is fine.
    exec("PRAGMA locking_mode=EXCLUSIVE");
    {
      Stmt s(*this, "PRAGMA journal_mode=WAL");
      if (!s.step()) fail("journal_mode");
      const std::string mode = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0));
      if (mode != "wal") fail("journal_mode is '" + mode + "', not 'wal'");
    }
    int version = 0;
    {
      Stmt s(*this, "PRAGMA user_version");
      if (s.step()) version = sqlite3_column_int(s.get(), 0);
    }
    if (version > kSchemaVersion) {
      fail("schema version " + std::to_string(version) + " is newer than this program's (" +
           std::to_string(kSchemaVersion) + ")");
    }
    set_synchronous("FULL");
    exec("BEGIN IMMEDIATE");
    exec(kSchema);
    exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
    exec("COMMIT");
    set_synchronous("NORMAL");
  } catch (...) {
    for (auto& [sql, s] : stmts_) sqlite3_finalize(s);
    stmts_.clear();
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

LeaseStore::~LeaseStore() {
  for (auto& [sql, s] : stmts_) sqlite3_finalize(s);
  sqlite3_close(db_);
}

void LeaseStore::fail(std::string_view what) const {
  std::string msg = "semaphore database '" + file_.string() + "': " + std::string(what);
  if (db_ != nullptr && sqlite3_errcode(db_) != SQLITE_OK) {
    msg += ": ";
    msg += sqlite3_errmsg(db_);
    if ((sqlite3_errcode(db_) & 0xff) == SQLITE_BUSY) msg += " (is another server using it?)";
  }
  throw std::runtime_error(msg);
}

void LeaseStore::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err != nullptr ? err : "error";
    sqlite3_free(err);
    std::string msg = "semaphore database '" + file_.string() + "': " + why;
    if ((sqlite3_errcode(db_) & 0xff) == SQLITE_BUSY) msg += " (is another server using it?)";
    throw std::runtime_error(msg);
  }
}

sqlite3_stmt* LeaseStore::prepare(const char* sql) const {
  auto it = stmts_.find(sql);
  if (it != stmts_.end()) return it->second;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK) {
    fail(std::string("prepare ") + sql);
  }
  stmts_.emplace(sql, s);
  return s;
}

void LeaseStore::set_synchronous(const char* level) const {
  exec((std::string("PRAGMA synchronous=") + level).c_str());
  // Read back: 1 NORMAL, 2 FULL.
  Stmt s(*this, "PRAGMA synchronous");
  const int want = std::string_view(level) == "FULL" ? 2 : 1;
  if (!s.step() || sqlite3_column_int(s.get(), 0) != want) {
    fail(std::string("PRAGMA synchronous=") + level + " did not take");
  }
}

std::optional<Lease> LeaseStore::open_lease() const {
  Stmt s(*this,
         "SELECT token, agent_id, request_id, granted_utime, expiry_utime, ended_utime, "
         "end_reason FROM grants WHERE ended_utime IS NULL");
  if (!s.step()) return std::nullopt;
  return read_grant(s.get()).lease;
}

std::vector<QueuedRequest> LeaseStore::queue() const {
  Stmt s(*this, "SELECT agent_id, request_id, enqueued_utime FROM queue ORDER BY position");
  std::vector<QueuedRequest> out;
  while (s.step()) {
    out.push_back(QueuedRequest{sqlite3_column_int(s.get(), 0), sqlite3_column_int64(s.get(), 1),
                                from_utime(sqlite3_column_int64(s.get(), 2))});
  }
  return out;
}

std::int64_t LeaseStore::last_token() const {
  Stmt s(*this, "SELECT value FROM meta WHERE key = 'last_token'");
  if (!s.step()) fail("meta.last_token is missing");
  return sqlite3_column_int64(s.get(), 0);
}

std::map<std::int32_t, std::int64_t> LeaseStore::last_request_ids() const {
  Stmt s(*this, "SELECT agent_id, last_request_id FROM agents");
  std::map<std::int32_t, std::int64_t> out;
  while (s.step()) out[sqlite3_column_int(s.get(), 0)] = sqlite3_column_int64(s.get(), 1);
  return out;
}

std::map<std::int32_t, std::int64_t> LeaseStore::last_granted_request_ids() const {
  Stmt s(*this, "SELECT agent_id, MAX(request_id) FROM grants GROUP BY agent_id");
  std::map<std::int32_t, std::int64_t> out;
  while (s.step()) out[sqlite3_column_int(s.get(), 0)] = sqlite3_column_int64(s.get(), 1);
  return out;
}

std::optional<GrantRecord> LeaseStore::grant(std::int64_t token) const {
  Stmt s(*this,
         "SELECT token, agent_id, request_id, granted_utime, expiry_utime, ended_utime, "
         "end_reason FROM grants WHERE token = ?1");
  s.bind(1, token);
  if (!s.step()) return std::nullopt;
  return read_grant(s.get());
}

std::vector<GrantRecord> LeaseStore::grants() const {
  Stmt s(*this,
         "SELECT token, agent_id, request_id, granted_utime, expiry_utime, ended_utime, "
         "end_reason FROM grants ORDER BY token");
  std::vector<GrantRecord> out;
  while (s.step()) out.push_back(read_grant(s.get()));
  return out;
}

Lease LeaseStore::grant(const QueuedRequest& req, Time at, Duration duration) {
  Lease lease{req.agent_id, req.request_id, 0, at, at + duration};
  set_synchronous("FULL");
  try {
    exec("BEGIN IMMEDIATE");
    lease.token = last_token() + 1;
    Stmt(*this, "UPDATE meta SET value = ?1 WHERE key = 'last_token'").bind(1, lease.token).run();
    Stmt(*this,
         "INSERT INTO grants(token, agent_id, request_id, granted_utime, expiry_utime) "
         "VALUES (?1, ?2, ?3, ?4, ?5)")
        .bind(1, lease.token)
        .bind(2, lease.agent_id)
        .bind(3, lease.request_id)
        .bind(4, to_utime(lease.granted))
        .bind(5, to_utime(lease.expiry))
        .run();
    Stmt(*this, "DELETE FROM queue WHERE agent_id = ?1").bind(1, req.agent_id).run();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    set_synchronous("NORMAL");
    throw;
  }
  set_synchronous("NORMAL");
  return lease;
}

void LeaseStore::end(std::int64_t token, Time at, std::string_view reason) {
  Stmt s(*this,
         "UPDATE grants SET ended_utime = ?2, end_reason = ?3 "
         "WHERE token = ?1 AND ended_utime IS NULL");
  s.bind(1, token).bind(2, to_utime(at)).bind(3, reason).run();
  if (sqlite3_changes(db_) != 1) fail("lease " + std::to_string(token) + " is not open");
}

void LeaseStore::enqueue(const QueuedRequest& req) {
  exec("BEGIN IMMEDIATE");
  try {
    Stmt(*this,
         "INSERT INTO queue(agent_id, request_id, enqueued_utime) VALUES (?1, ?2, ?3) "
         "ON CONFLICT(agent_id) DO UPDATE SET request_id = excluded.request_id")
        .bind(1, req.agent_id)
        .bind(2, req.request_id)
        .bind(3, to_utime(req.enqueued))
        .run();
    Stmt(*this,
         "INSERT INTO agents(agent_id, last_request_id) VALUES (?1, ?2) "
         "ON CONFLICT(agent_id) DO UPDATE SET last_request_id = "
         "MAX(last_request_id, excluded.last_request_id)")
        .bind(1, req.agent_id)
        .bind(2, req.request_id)
        .run();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void LeaseStore::dequeue(std::int32_t agent_id) {
  Stmt(*this, "DELETE FROM queue WHERE agent_id = ?1").bind(1, agent_id).run();
}

}  // namespace aerie
