#include "protocol/sqlite.hpp"

#include <sqlite3.h>

#include <utility>

namespace aerie::sqlite {

namespace {

int open_flags(OpenMode mode) {
  switch (mode) {
    case OpenMode::kReadOnly:
      return SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX;
    case OpenMode::kReadWrite:
      return SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
    case OpenMode::kReadWriteCreate:
      break;
  }
  return SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
}

}  // namespace

// --- Database ----------------------------------------------------------------------------------

Database::Database(const std::filesystem::path& file, OpenMode mode, std::string label)
    : file_(file), label_(std::move(label)) {
  const int rc = sqlite3_open_v2(file.c_str(), &db_, open_flags(mode), nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(label_ + " '" + file_.string() + "': cannot open: " + why, rc, why);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() {
  if (db_ == nullptr) return;
  if (wal_hook_) sqlite3_wal_hook(db_, nullptr, nullptr);
  sqlite3_close_v2(db_);
}

Database::Database(Database&& other) noexcept
    : file_(std::move(other.file_)),
      label_(std::move(other.label_)),
      db_(std::exchange(other.db_, nullptr)),
      wal_hook_(std::move(other.wal_hook_)) {}

void Database::fail(std::string_view what) const {
  std::string msg = label_ + " '" + file_.string() + "': " + std::string(what);
  int code = 0;
  std::string reason;
  if (db_ != nullptr && sqlite3_errcode(db_) != SQLITE_OK) {
    code = sqlite3_extended_errcode(db_);
    reason = sqlite3_errmsg(db_);
    msg += ": " + reason;
  }
  throw Error(msg, code, reason);
}

void Database::exec(std::string_view sql) const {
  const char* p = sql.data();
  const char* const end = sql.data() + sql.size();
  while (p < end) {
    sqlite3_stmt* s = nullptr;
    const char* tail = nullptr;
    if (sqlite3_prepare_v2(db_, p, static_cast<int>(end - p), &s, &tail) != SQLITE_OK) {
      fail(std::string(p, end));
    }
    p = tail;
    if (s == nullptr) continue;  // whitespace or a comment
    Statement st(*this, s);
    while (st.step()) {
    }
  }
}

Statement Database::prepare(std::string_view sql) const {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                         &s, nullptr) != SQLITE_OK) {
    fail("prepare " + std::string(sql));
  }
  return Statement(*this, s);
}

std::string Database::query_text(std::string_view sql) const {
  Statement s = prepare(sql);
  return s.step() ? std::string(s.column_text(0)) : std::string();
}

std::int64_t Database::query_int(std::string_view sql) const {
  Statement s = prepare(sql);
  return s.step() ? s.column_int64(0) : 0;
}

void Database::busy_timeout(std::chrono::milliseconds timeout) const {
  sqlite3_busy_timeout(db_, static_cast<int>(timeout.count()));
}

std::int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }

int Database::changes() const { return sqlite3_changes(db_); }

void Database::on_wal_commit(std::function<void(int pages)> f) {
  if (!f) {
    sqlite3_wal_hook(db_, nullptr, nullptr);
    wal_hook_.reset();
    return;
  }
  wal_hook_ = std::make_unique<std::function<void(int)>>(std::move(f));
  sqlite3_wal_hook(
      db_,
      [](void* hook, sqlite3*, const char*, int pages) {
        (*static_cast<std::function<void(int)>*>(hook))(pages);
        return SQLITE_OK;
      },
      wal_hook_.get());
}

bool Database::checkpoint_passive() const {
  int log = 0, copied = 0;
  const int rc = sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, &log, &copied);
  if (rc == SQLITE_OK) return true;
  if ((rc & 0xff) == SQLITE_BUSY) return false;
  fail("checkpoint");
}

void Database::rollback_quietly() const noexcept {
  if (db_ != nullptr && sqlite3_get_autocommit(db_) == 0) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

// --- Statement ---------------------------------------------------------------------------------

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), s_(std::exchange(other.s_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(s_);
    db_ = other.db_;
    s_ = std::exchange(other.s_, nullptr);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(s_); }

void Statement::check(int rc, const char* what) const {
  if (rc != SQLITE_OK) db_->fail(std::string(what) + " in " + std::string(sql()));
}

Statement& Statement::bind(int i, std::int64_t v) {
  check(sqlite3_bind_int64(s_, i, v), "bind");
  return *this;
}

Statement& Statement::bind(int i, std::string_view text) {
  check(sqlite3_bind_text(s_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT),
        "bind");
  return *this;
}

Statement& Statement::bind_null(int i) {
  check(sqlite3_bind_null(s_, i), "bind");
  return *this;
}

Statement& Statement::bind_static(int i, std::string_view text) {
  check(sqlite3_bind_text(s_, i, text.data(), static_cast<int>(text.size()), SQLITE_STATIC),
        "bind");
  return *this;
}

Statement& Statement::bind_blob_static(int i, std::span<const std::uint8_t> blob) {
  check(sqlite3_bind_blob(s_, i, blob.data(), static_cast<int>(blob.size()), SQLITE_STATIC),
        "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(s_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // The statement's error is the connection's until it is reset; reset it so it can run again.
  std::string msg = db_->label() + " '" + db_->file().string() + "': " + std::string(sql()) + ": " +
                    sqlite3_errmsg(db_->db_);
  const int code = sqlite3_extended_errcode(db_->db_);
  sqlite3_reset(s_);
  throw Error(msg, code);
}

void Statement::run() {
  while (step()) {
  }
  sqlite3_reset(s_);
}

void Statement::reset() { sqlite3_reset(s_); }

bool Statement::is_null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }

std::int64_t Statement::column_int64(int c) const { return sqlite3_column_int64(s_, c); }

int Statement::column_int(int c) const { return sqlite3_column_int(s_, c); }

std::string_view Statement::column_text(int c) const {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s_, c));
  if (t == nullptr) return {};
  return std::string_view(t, static_cast<std::size_t>(sqlite3_column_bytes(s_, c)));
}

std::span<const std::uint8_t> Statement::column_blob(int c) const {
  const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(s_, c));
  return {b, static_cast<std::size_t>(sqlite3_column_bytes(s_, c))};
}

std::string_view Statement::sql() const {
  const char* s = sqlite3_sql(s_);
  return s != nullptr ? std::string_view(s) : std::string_view();
}

// --- Transaction -------------------------------------------------------------------------------

Transaction::Transaction(const Database& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (open_) db_.rollback_quietly();
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

}  // namespace aerie::sqlite
