// The agent's side of the drop-box semaphore (see semaphore/lease_server.hpp for the protocol).
// A node: it reacts to messages and timers only.
//
//   LeaseClient box(bus, ex, agent_id, signer, verifier);
//   box.on_state_change([&](LeaseState s) { ... });
//   box.request();                 // on arrival at the waiting point
//   // kHolding: fly over the box, drop while box.holding(), then:
//   box.release();
//   // kUnreachable: drop in the dropping zone instead.
//
// States: Idle -> Requesting (request sent, no answer yet) -> Queued (the server answered
// QUEUED) -> Holding (granted) -> Idle (released, or the lease ran out). Requesting or Queued
// with no answer from the server for `unreachable_after` -> Unreachable, which stays until the
// next request(). While Requesting or Queued the request is re-sent every `retry_interval`
// (same request id, so the server queues it once; it doubles as the waiting agent's keep-alive).
//
// Lease margin: the grant carries the lease's expiry on the server clock. The client believes
// it holds the box from the grant's arrival until `safety_margin` before that expiry (or until
// it releases), and then leaves Holding by itself. The margin must exceed the worst clock
// offset between agent and ground station (GNSS-disciplined clocks in the field; exactly zero in
// lockstep runs, where every node reads the same simulated clock) plus the time the drop takes
// to stop once holding() turns false. Under that assumption the intervals in which clients
// believe they hold the box lie inside the server's leases, which never overlap.
//
// A grant the client did not ask for (an abandoned request, a previous incarnation's lease) is
// released at once. Tokens the client has seen only grow: an older grant is ignored.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string_view>

#include "aerie_msgs/dropbox_deny_t.hpp"
#include "aerie_msgs/dropbox_grant_t.hpp"
#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/dropbox_request_t.hpp"
#include "protocol/bus.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"

namespace aerie {

// name_of: "IDLE", "REQUESTING", "QUEUED", "HOLDING", "UNREACHABLE".
AERIE_ENUM(LeaseState, std::uint8_t, kIdle, kRequesting, kQueued, kHolding, kUnreachable);

struct LeaseClientOptions {
  Duration retry_interval = std::chrono::seconds(1);     // re-send of a pending request, > 0
  Duration unreachable_after = std::chrono::seconds(5);  // silence before Unreachable, > 0
  Duration safety_margin = std::chrono::seconds(2);      // see "Lease margin" above, >= 0
};

class LeaseClient {
 public:
  using StateHandler = std::function<void(LeaseState)>;

  // @param agent_id 1..header_t::MAX_AGENT; also the header.sender of what the client sends.
  // @pre bus, executor, signer and verifier outlive the client.
  // @throws std::invalid_argument for an agent id out of range or options out of range.
  LeaseClient(Bus& bus, Executor& executor, std::int32_t agent_id, const Signer& signer,
              Verifier& verifier, LeaseClientOptions options = {});
  LeaseClient(const LeaseClient&) = delete;
  LeaseClient& operator=(const LeaseClient&) = delete;

  // Asks for the box with a new request id. Only from Idle or Unreachable; returns false (and
  // does nothing) in the other states.
  bool request();
  // Holding: releases the lease. Requesting, Queued: withdraws the request. Then Idle.
  // Idle, Unreachable: nothing.
  void release();

  LeaseState state() const { return state_; }
  // True while the lease is believed held: Holding and before holding_until().
  bool holding() const;
  // The current lease's fencing token (0 unless Holding); pass it along with the drop.
  std::int64_t token() const { return state_ == LeaseState::kHolding ? token_ : 0; }
  // End of the believed lease on the local clock: server expiry minus the safety margin.
  Time holding_until() const { return holding_until_; }
  // 1-based place in the queue from the server's last QUEUED answer (0 unless Queued).
  std::int32_t queue_position() const { return state_ == LeaseState::kQueued ? position_ : 0; }
  std::int64_t request_id() const { return request_id_; }
  std::int32_t agent_id() const { return agent_id_; }

  // Called after every state change, with the new state. May call request() or release();
  // must not destroy the client.
  void on_state_change(StateHandler handler) { handler_ = std::move(handler); }

  const DropCounter& drops() const { return drops_; }

 private:
  void on_grant(const aerie_msgs::dropbox_grant_t& g);
  void on_deny(const aerie_msgs::dropbox_deny_t& d);
  void start_request();
  void send_request();
  void send_release(std::int64_t token);
  void retry_tick();
  void set_state(LeaseState s);
  bool pending() const {
    return state_ == LeaseState::kRequesting || state_ == LeaseState::kQueued;
  }

  Executor& executor_;
  std::int32_t agent_id_;
  LeaseClientOptions options_;
  Publisher<aerie_msgs::dropbox_request_t> request_pub_;
  Publisher<aerie_msgs::dropbox_release_t> release_pub_;
  LeaseState state_ = LeaseState::kIdle;
  std::int64_t request_id_ = 0;
  std::int64_t token_ = 0;
  std::int64_t highest_token_ = 0;  // largest token seen in a grant to this agent
  std::int32_t position_ = 0;
  Time holding_until_;
  Time last_answer_;  // last answer from the server to the pending request (or its first send)
  StateHandler handler_;
  DropCounter drops_;
  TimerHandle retry_timer_;
  TimerHandle expiry_timer_;
  Subscription grant_sub_;
  Subscription deny_sub_;
};

}  // namespace aerie
