// One thin RAII layer over SQLite's C API for every Aerie database (the drop-box semaphore's
// lease store, the telemetry recorder and the flight-log readers): a connection, prepared
// statements, transactions. Its own target (aerie_sqlite), so only what stores something links
// SQLite; the agent never does.
//
// Why not SQLiteCpp (Debian libsqlitecpp-dev 3.2.1): its exceptions carry SQLite's message but
// not the file, so every call site would catch and rethrow to name it; it prepares with
// sqlite3_prepare_v2 (no SQLITE_PREPARE_PERSISTENT for statements kept for a process's life); it
// binds text without a copy only from NUL-terminated strings (the recorder binds string_views of
// channel names per row); each Column it returns copies a shared_ptr; and the WAL hook and
// checkpoints the recorder needs are not wrapped, so the raw handle would leak out anyway. What
// the three stores use is this file: a few hundred lines, no extra package.
//
// Errors: every failure throws sqlite::Error, a std::runtime_error whose message is
// "<label> '<file>': <what>: <SQLite's message>" (label e.g. "telemetry database"). SQL is only
// run through prepared statements; values are always bound, never formatted into SQL.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace aerie::sqlite {

class Error : public std::runtime_error {
 public:
  Error(const std::string& message, int code, std::string reason = {})
      : std::runtime_error(message), code_(code), reason_(std::move(reason)) {}
  // SQLite's extended result code (SQLITE_BUSY = 5, ...; 0 when the error is not SQLite's).
  int code() const { return code_; }
  // SQLite's own message ("file is not a database"); empty when the error is not SQLite's.
  const std::string& reason() const { return reason_; }
  // The database is locked by another connection (SQLITE_BUSY, SQLITE_LOCKED).
  bool busy() const { return (code_ & 0xff) == 5 || (code_ & 0xff) == 6; }

 private:
  int code_;
  std::string reason_;
};

enum class OpenMode { kReadOnly, kReadWrite, kReadWriteCreate };

class Statement;

// One connection to one database file. Not thread-safe (SQLITE_OPEN_NOMUTEX): one thread at a
// time. Move-only.
class Database {
 public:
  // @throws Error naming `file` when it cannot be opened (missing with kReadOnly/kReadWrite, no
  //         permission, missing folder). A file that is not a database opens; the first
  //         statement that reads it throws.
  Database(const std::filesystem::path& file, OpenMode mode, std::string label);
  ~Database();
  Database(Database&& other) noexcept;
  Database& operator=(Database&&) = delete;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::filesystem::path& file() const { return file_; }
  const std::string& label() const { return label_; }

  // Runs every statement of `sql` (schema scripts, PRAGMA, BEGIN/COMMIT), each prepared and
  // stepped to its end; rows are discarded. For SQL without values only.
  void exec(std::string_view sql) const;
  // Prepares one statement. @throws Error naming the file and the SQL.
  Statement prepare(std::string_view sql) const;

  // A PRAGMA's value after setting or reading it: "PRAGMA journal_mode" -> "wal".
  std::string query_text(std::string_view sql) const;
  std::int64_t query_int(std::string_view sql) const;

  // How long a statement waits for another connection's lock before failing busy.
  void busy_timeout(std::chrono::milliseconds timeout) const;
  std::int64_t last_insert_rowid() const;
  // Rows changed by the last INSERT, UPDATE or DELETE.
  int changes() const;

  // Called after each commit in WAL mode with the number of pages in the log (SQLite's WAL
  // hook; the callback must not use this connection). Empty: none.
  void on_wal_commit(std::function<void(int pages)> f);
  // A PASSIVE checkpoint: copies what it can without waiting for readers or writers.
  // @returns false when another connection held a lock (SQLITE_BUSY); @throws Error otherwise.
  bool checkpoint_passive() const;

  // Throws Error "<label> 'FILE': <what>: <SQLite's last message>" (the message only when the
  // connection has an error).
  [[noreturn]] void fail(std::string_view what) const;

  // Rolls back an open transaction, if any (never throws; for error paths).
  void rollback_quietly() const noexcept;

 private:
  friend class Statement;
  std::filesystem::path file_;
  std::string label_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<std::function<void(int)>> wal_hook_;  // stable address for SQLite
};

// A prepared statement, finalized when destroyed. Bind parameters (1-based, ?1 ...), step,
// read columns (0-based), reset to run it again with new values. Move-only; @pre its Database
// outlives it.
class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, std::string_view text);  // copied
  Statement& bind_null(int i);
  // Not copied: `text` / `blob` must stay valid until the next reset() or step() to the end.
  Statement& bind_static(int i, std::string_view text);
  Statement& bind_blob_static(int i, std::span<const std::uint8_t> blob);

  // One step: true while there is a row to read, false when done. @throws Error naming the SQL.
  bool step();
  // Steps to the end and resets (for statements without rows).
  void run();
  // Back to the start, keeping the bindings (they are re-bound per row anyway).
  void reset();

  bool is_null(int column) const;
  std::int64_t column_int64(int column) const;
  int column_int(int column) const;
  // Views into SQLite's row: valid until the next step() or reset().
  std::string_view column_text(int column) const;
  std::span<const std::uint8_t> column_blob(int column) const;

  std::string_view sql() const;

 private:
  friend class Database;
  Statement(const Database& db, sqlite3_stmt* s) : db_(&db), s_(s) {}
  void check(int rc, const char* what) const;

  const Database* db_;
  sqlite3_stmt* s_;
};

// BEGIN IMMEDIATE (the write lock at once) on construction; ROLLBACK on destruction unless
// commit() ran.
class Transaction {
 public:
  explicit Transaction(const Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  const Database& db_;
  bool open_ = true;
};

}  // namespace aerie::sqlite
