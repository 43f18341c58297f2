// Node that announces its owner on the bus: one heartbeat_t per second (period configurable),
// signed, which the ground station and the agents use to tell a live link from a lost one.
#pragma once

#include <cstdint>

#include "aerie_msgs/heartbeat_t.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"

namespace aerie {

class HeartbeatNode {
 public:
  // Signed heartbeats from signer.node_id(). @param role one of heartbeat_t::ROLE_*, the
  // signer's role in the roster (receivers refuse another). @pre bus, executor and signer
  // outlive the node.
  HeartbeatNode(Bus& bus, Executor& executor, const Signer& signer, std::int8_t role,
                Duration period = std::chrono::seconds(1));

  std::int64_t sent() const { return publisher_.last_seq(); }

 private:
  void beat();

  Executor& executor_;
  Publisher<aerie_msgs::heartbeat_t> publisher_;
  std::int8_t role_;
  Time start_;
  TimerHandle timer_;
};

}  // namespace aerie
