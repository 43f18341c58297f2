// Durable state of the drop-box lease server, in one SQLite file: the grant log (every lease
// ever granted, with its fencing token, its expiry and how it ended), the waiting queue, and the
// last request id seen from each agent. A ground-station restart reads it back, so it neither
// forgets the holder nor grants the box twice, and fencing tokens keep increasing.
//
// Durability: WAL journal. A grant is a safety decision and commits with synchronous=FULL (on
// disk before the grant is sent); everything else commits with synchronous=NORMAL, which after a
// power loss may lose the last few queue changes or releases, never a grant: a lost release only
// makes the holder's lease run to its expiry. The connection holds the file's lock exclusively
// for its whole life, so a second server on the same file fails at start instead of granting
// the box a second time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/sqlite.hpp"
#include "protocol/time.hpp"

namespace aerie {

// One lease: the holder and its fencing token.
struct Lease {
  std::int32_t agent_id = 0;
  std::int64_t request_id = 0;
  std::int64_t token = 0;  // >= 1, strictly increasing over the file's life
  Time granted;            // server clock
  Time expiry;             // server clock; the lease ends then unless released earlier
};

// A request waiting its turn. Queue order is enqueue order (first come, first served).
struct QueuedRequest {
  std::int32_t agent_id = 0;
  std::int64_t request_id = 0;
  Time enqueued;  // server clock
};

// One row of the grant log.
struct GrantRecord {
  Lease lease;
  std::optional<Time> ended;  // empty while the lease is open
  std::string end_reason;     // "released", "expired", "superseded", ...
};

class LeaseStore {
 public:
  // Opens the database at `file`, creating it and its schema when missing.
  // @throws std::runtime_error whose message names `file` when it cannot be opened or created
  //         (missing directory, no permission), is not an SQLite database, has a schema newer
  //         than this code, or is in use by another server.
  explicit LeaseStore(const std::filesystem::path& file);
  ~LeaseStore();
  LeaseStore(const LeaseStore&) = delete;
  LeaseStore& operator=(const LeaseStore&) = delete;

  // The open lease, if any (at most one: the schema enforces it).
  std::optional<Lease> open_lease() const;
  // Waiting requests, first come first.
  std::vector<QueuedRequest> queue() const;
  // The largest token ever granted; 0 for a new file.
  std::int64_t last_token() const;
  // Per agent, the largest request id seen.
  std::map<std::int32_t, std::int64_t> last_request_ids() const;
  // Per agent, the request id of its latest grant.
  std::map<std::int32_t, std::int64_t> last_granted_request_ids() const;
  // The grant with `token`, if it was ever granted.
  std::optional<GrantRecord> grant(std::int64_t token) const;
  // The whole grant log, in token order.
  std::vector<GrantRecord> grants() const;

  // Grants a new lease to `req` from `at` for `duration`, with token last_token() + 1, and
  // removes the agent from the queue. Committed with synchronous=FULL before it returns.
  // @pre no lease is open. @throws std::runtime_error (naming the file) when the commit fails;
  //      nothing is granted then.
  Lease grant(const QueuedRequest& req, Time at, Duration duration);
  // Ends the open lease `token` at `at`. @throws std::runtime_error when it is not open.
  void end(std::int64_t token, Time at, std::string_view reason);
  // Appends `req` to the queue (replacing a queued request of the same agent in place) and
  // records its request id.
  void enqueue(const QueuedRequest& req);
  // Removes the agent's request from the queue, if there is one.
  void dequeue(std::int32_t agent_id);

  const std::filesystem::path& file() const { return db_.file(); }

 private:
  class Use;
  // The statement of `sql` (a literal), prepared on first use and kept.
  sqlite::Statement& statement(const char* sql) const;
  void set_synchronous(const char* level) const;

  sqlite::Database db_;
  mutable std::map<const char*, sqlite::Statement> stmts_;  // keyed by the SQL literal
};

}  // namespace aerie
