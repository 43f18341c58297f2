#include "protocol/heartbeat.hpp"

#include "protocol/channels.hpp"

namespace aerie {

HeartbeatNode::HeartbeatNode(Bus& bus, Executor& executor, const Signer& signer, std::int8_t role,
                             Duration period)
    : executor_(executor),
      publisher_(bus, executor, std::string(channels::kHeartbeat), signer.node_id(), &signer),
      role_(role),
      start_(executor.now()),
      timer_(executor.every(
          period, [this] { beat(); }, Duration::zero())) {}

void HeartbeatNode::beat() {
  aerie_msgs::heartbeat_t msg{};
  msg.role = role_;
  msg.uptime = to_seconds(executor_.now() - start_);
  publisher_.publish(msg);
}

}  // namespace aerie
