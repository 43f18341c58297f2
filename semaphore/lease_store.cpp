#include "semaphore/lease_store.hpp"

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

GrantRecord read_grant(const sqlite::Statement& s) {
  GrantRecord g;
  g.lease.token = s.column_int64(0);
  g.lease.agent_id = s.column_int(1);
  g.lease.request_id = s.column_int64(2);
  g.lease.granted = from_utime(s.column_int64(3));
  g.lease.expiry = from_utime(s.column_int64(4));
  if (!s.is_null(5)) g.ended = from_utime(s.column_int64(5));
  g.end_reason = std::string(s.column_text(6));
  return g;
}

}  // namespace

// A kept statement in use: reset when it goes out of scope, so no read stays open.
class LeaseStore::Use {
 public:
  Use(const LeaseStore& store, const char* sql) : s_(store.statement(sql)) {}
  ~Use() { s_.reset(); }
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;

  Use& bind(int i, std::int64_t v) {
    s_.bind(i, v);
    return *this;
  }
  Use& bind(int i, std::string_view v) {
    s_.bind(i, v);
    return *this;
  }
  bool step() { return s_.step(); }
  void run() { s_.run(); }
  const sqlite::Statement& row() const { return s_; }

 private:
  sqlite::Statement& s_;
};

LeaseStore::LeaseStore(const std::filesystem::path& file)
    : db_(file, sqlite::OpenMode::kReadWriteCreate, "semaphore database") {
  try {
    // Exclusive locking: the first write takes the lock and keeps it until close, so a second
    // server on the same file fails here. WAL without shared memory then, which is fine.
    db_.exec("PRAGMA locking_mode=EXCLUSIVE");
    const std::string mode = db_.query_text("PRAGMA journal_mode=WAL");
    if (mode != "wal") db_.fail("journal_mode is '" + mode + "', not 'wal'");
    const std::int64_t version = db_.query_int("PRAGMA user_version");
    if (version > kSchemaVersion) {
      db_.fail("schema version " + std::to_string(version) + " is newer than this program's (" +
               std::to_string(kSchemaVersion) + ")");
    }
    set_synchronous("FULL");
    sqlite::Transaction t(db_);
    db_.exec(kSchema);
    // PRAGMA takes no bound values; the version is this program's constant.
    db_.exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
    t.commit();
    set_synchronous("NORMAL");
  } catch (const sqlite::Error& e) {
    if (!e.busy()) throw;
    throw sqlite::Error(std::string(e.what()) + " (is another server using it?)", e.code(),
                        e.reason());
  }
}

// The kept statements are members declared after the connection: they are finalized first.
LeaseStore::~LeaseStore() = default;

sqlite::Statement& LeaseStore::statement(const char* sql) const {
  auto it = stmts_.find(sql);
  if (it == stmts_.end()) it = stmts_.emplace(sql, db_.prepare(sql)).first;
  return it->second;
}

void LeaseStore::set_synchronous(const char* level) const {
  const bool full = std::string_view(level) == "FULL";
  Use(*this, full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL").run();
  // Read back: 1 NORMAL, 2 FULL.
  Use s(*this, "PRAGMA synchronous");
  if (!s.step() || s.row().column_int(0) != (full ? 2 : 1)) {
    db_.fail(std::string("PRAGMA synchronous=") + level + " did not take");
  }
}

std::optional<Lease> LeaseStore::open_lease() const {
  Use s(*this,
        "SELECT token, agent_id, request_id, granted_utime, expiry_utime, ended_utime, "
        "end_reason FROM grants WHERE ended_utime IS NULL");
  if (!s.step()) return std::nullopt;
  return read_grant(s.row()).lease;
}

std::vector<QueuedRequest> LeaseStore::queue() const {
  Use s(*this, "SELECT agent_id, request_id, enqueued_utime FROM queue ORDER BY position");
  std::vector<QueuedRequest> out;
  while (s.step()) {
    out.push_back(QueuedRequest{s.row().column_int(0), s.row().column_int64(1),
                                from_utime(s.row().column_int64(2))});
  }
  return out;
}

std::int64_t LeaseStore::last_token() const {
  Use s(*this, "SELECT value FROM meta WHERE key = 'last_token'");
  if (!s.step()) db_.fail("meta.last_token is missing");
  return s.row().column_int64(0);
}

std::map<std::int32_t, std::int64_t> LeaseStore::last_request_ids() const {
  Use s(*this, "SELECT agent_id, last_request_id FROM agents");
  std::map<std::int32_t, std::int64_t> out;
  while (s.step()) out[s.row().column_int(0)] = s.row().column_int64(1);
  return out;
}

std::map<std::int32_t, std::int64_t> LeaseStore::last_granted_request_ids() const {
  Use s(*this, "SELECT agent_id, MAX(request_id) FROM grants GROUP BY agent_id");
  std::map<std::int32_t, std::int64_t> out;
  while (s.step()) out[s.row().column_int(0)] = s.row().column_int64(1);
  return out;
}

std::optional<GrantRecord> LeaseStore::grant(std::int64_t token) const {
  Use s(*this,
        "SELECT token, agent_id, request_id, granted_utime, expiry_utime, ended_utime, "
        "end_reason FROM grants WHERE token = ?1");
  s.bind(1, token);
  if (!s.step()) return std::nullopt;
  return read_grant(s.row());
}

std::vector<GrantRecord> LeaseStore::grants() const {
  Use s(*this,
        "SELECT token, agent_id, request_id, granted_utime, expiry_utime, ended_utime, "
        "end_reason FROM grants ORDER BY token");
  std::vector<GrantRecord> out;
  while (s.step()) out.push_back(read_grant(s.row()));
  return out;
}

Lease LeaseStore::grant(const QueuedRequest& req, Time at, Duration duration) {
  Lease lease{req.agent_id, req.request_id, 0, at, at + duration};
  set_synchronous("FULL");
  try {
    Use(*this, "BEGIN IMMEDIATE").run();
    lease.token = last_token() + 1;
    Use(*this, "UPDATE meta SET value = ?1 WHERE key = 'last_token'").bind(1, lease.token).run();
    Use(*this,
        "INSERT INTO grants(token, agent_id, request_id, granted_utime, expiry_utime) "
        "VALUES (?1, ?2, ?3, ?4, ?5)")
        .bind(1, lease.token)
        .bind(2, lease.agent_id)
        .bind(3, lease.request_id)
        .bind(4, to_utime(lease.granted))
        .bind(5, to_utime(lease.expiry))
        .run();
    Use(*this, "DELETE FROM queue WHERE agent_id = ?1").bind(1, req.agent_id).run();
    Use(*this, "COMMIT").run();
  } catch (...) {
    db_.rollback_quietly();
    set_synchronous("NORMAL");
    throw;
  }
  set_synchronous("NORMAL");
  return lease;
}

void LeaseStore::end(std::int64_t token, Time at, std::string_view reason) {
  Use s(*this,
        "UPDATE grants SET ended_utime = ?2, end_reason = ?3 "
        "WHERE token = ?1 AND ended_utime IS NULL");
  s.bind(1, token).bind(2, to_utime(at)).bind(3, reason).run();
  if (db_.changes() != 1) db_.fail("lease " + std::to_string(token) + " is not open");
}

void LeaseStore::enqueue(const QueuedRequest& req) {
  Use(*this, "BEGIN IMMEDIATE").run();
  try {
    Use(*this,
        "INSERT INTO queue(agent_id, request_id, enqueued_utime) VALUES (?1, ?2, ?3) "
        "ON CONFLICT(agent_id) DO UPDATE SET request_id = excluded.request_id")
        .bind(1, req.agent_id)
        .bind(2, req.request_id)
        .bind(3, to_utime(req.enqueued))
        .run();
    Use(*this,
        "INSERT INTO agents(agent_id, last_request_id) VALUES (?1, ?2) "
        "ON CONFLICT(agent_id) DO UPDATE SET last_request_id = "
        "MAX(last_request_id, excluded.last_request_id)")
        .bind(1, req.agent_id)
        .bind(2, req.request_id)
        .run();
    Use(*this, "COMMIT").run();
  } catch (...) {
    db_.rollback_quietly();
    throw;
  }
}

void LeaseStore::dequeue(std::int32_t agent_id) {
  Use(*this, "DELETE FROM queue WHERE agent_id = ?1").bind(1, agent_id).run();
}

}  // namespace aerie
