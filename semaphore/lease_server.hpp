// The drop-box lease server: only one MAV at a time may be over the drop box. Runs inside the
// ground station as a node (messages and timers only, no sleeps, no threads).
//
// Protocol (channels in protocol/channels.hpp, every message signed):
// - dropbox_request_t (agent -> gs): "I want the box", with a request id unique per agent.
//   The server queues requests first come, first served. An agent whose turn has come gets a
//   dropbox_grant_t (a lease with an absolute expiry on the server clock and a fencing token
//   that strictly increases over the server's life, across restarts). While it waits it gets a
//   dropbox_deny_t QUEUED with its 1-based place. Requests are idempotent: the same request id
//   again does not queue twice; from the holder it re-sends the grant.
// - A holder's new request (a new request id) ends its old lease; it queues again.
// - A waiting agent must re-send its request at least every `queue_timeout`; one that stayed
//   silent longer is skipped (dropped from the queue) when its turn comes.
// - dropbox_release_t (agent -> gs) with the lease's token frees the box and grants the next
//   one. A release under an ended lease's token is refused with deny STALE_TOKEN, one under a
//   token the agent never held with NOT_HOLDER; both are logged. Token 0 withdraws the agent's
//   waiting request.
// - A lease nobody released ends at its expiry (a crashed or silent holder blocks the box for at
//   most one lease).
// - Requests and releases that the Verifier refuses (unsigned, not an agent of the roster, for
//   another agent than the signer, bad signature, stale, replayed) are logged and dropped.
//
// Every state change is written to the LeaseStore (SQLite) before it is announced.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "aerie_msgs/dropbox_deny_t.hpp"
#include "aerie_msgs/dropbox_grant_t.hpp"
#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/dropbox_request_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "protocol/bus.hpp"
#include "protocol/config.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"
#include "semaphore/lease_store.hpp"

namespace aerie {

struct LeaseServerOptions {
  std::filesystem::path database;             // SQLite file; created when missing
  Duration lease = std::chrono::seconds(20);  // lifetime of a grant, > 0
  // A waiting agent silent for longer than this is skipped when its turn comes. > 0; must be
  // well above the clients' retry interval (LeaseClientOptions::retry_interval, 1 s).
  Duration queue_timeout = std::chrono::seconds(10);

  // Reads `database` (a path, relative to the working directory), `lease_s` and
  // `queue_timeout_s` [s] from `c`; absent keys keep the defaults above.
  // @throws ConfigError for a missing database key, a non-positive duration or a wrong type.
  static LeaseServerOptions from_config(const Config& c);
};

struct LeaseServerStats {
  std::uint64_t requests = 0;  // authenticated requests handled
  std::uint64_t releases = 0;  // releases that freed the box
  std::uint64_t grants = 0;    // leases granted
  std::uint64_t regrants = 0;  // grants re-sent to a holder that asked again
  std::uint64_t expiries = 0;  // leases that ran out
  std::uint64_t refused = 0;   // releases and fence checks refused (STALE_TOKEN, NOT_HOLDER)
  std::uint64_t ignored = 0;   // requests with an old or already served request id
  std::uint64_t skipped = 0;   // waiting agents dropped from the queue for silence
  DropCounter drops;           // undecodable and unauthenticated messages
};

class LeaseServer {
 public:
  // Opens the store, restores the holder and the queue, and starts serving. A restored lease
  // already past its expiry ends at once; restored waiting agents count as heard from now.
  // @pre bus, executor, signer and verifier outlive the server.
  // @throws std::invalid_argument for a non-positive lease or queue timeout;
  //         std::runtime_error naming the database file when it cannot be opened.
  LeaseServer(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
              LeaseServerOptions options);
  LeaseServer(const LeaseServer&) = delete;
  LeaseServer& operator=(const LeaseServer&) = delete;

  // The current lease, if any (it may be past its expiry until the expiry timer has run).
  const std::optional<Lease>& holder() const { return holder_; }
  // Agents waiting, first come first.
  std::vector<QueuedRequest> queue() const;

  // The fence for the drop itself: true iff `token` is agent `agent_id`'s current lease and it
  // has not expired. A refusal is logged and counted.
  bool check_fence(std::int32_t agent_id, std::int64_t token);

  const LeaseServerStats& stats() const { return stats_; }
  const LeaseStore& store() const { return store_; }
  const LeaseServerOptions& options() const { return options_; }

 private:
  struct Waiting {
    QueuedRequest request;
    Time last_heard;
  };

  void on_request(const aerie_msgs::dropbox_request_t& r);
  void on_release(const aerie_msgs::dropbox_release_t& r);
  void expire_if_due();
  void end_lease(std::string_view reason);
  void grant_next();
  void send_grant(const Lease& lease);
  void send_deny(std::int32_t agent, std::int64_t request_id, std::int64_t token,
                 std::int8_t reason, std::int32_t position, std::string detail);
  std::deque<Waiting>::iterator find_waiting(std::int32_t agent);

  Executor& executor_;
  LeaseServerOptions options_;
  LeaseStore store_;
  Publisher<aerie_msgs::dropbox_grant_t> grant_pub_;
  Publisher<aerie_msgs::dropbox_deny_t> deny_pub_;
  std::optional<Lease> holder_;
  std::deque<Waiting> queue_;
  std::map<std::int32_t, std::int64_t> last_request_;  // largest request id seen per agent
  std::map<std::int32_t, std::int64_t> last_granted_;  // request id of each agent's last grant
  LeaseServerStats stats_;
  TimerHandle expiry_timer_;
  TimerHandle start_timer_;
  Subscription request_sub_;
  Subscription release_sub_;
};

}  // namespace aerie
