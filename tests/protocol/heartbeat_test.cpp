#include "protocol/heartbeat.hpp"

#include <gtest/gtest.h>

#include "protocol/channels.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

TEST(HeartbeatNode, BeatsOncePerSecondFromStart) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  std::vector<aerie_msgs::heartbeat_t> got;
  auto sub = subscribe<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat),
      [&](const aerie_msgs::heartbeat_t& h, std::string_view) { got.push_back(h); });
  const Signer signer(2, simulation_key(2));
  HeartbeatNode node(bus, ex, signer, aerie_msgs::heartbeat_t::ROLE_AGENT);
  ex.run_for(10s);
  ASSERT_EQ(got.size(), 11u);
  EXPECT_DOUBLE_EQ(got.back().uptime, 10.0);
  EXPECT_EQ(got.back().header.sender, 2);
  EXPECT_EQ(got.back().role, aerie_msgs::heartbeat_t::ROLE_AGENT);
  EXPECT_EQ(node.sent(), 11);
  Verifier verifier(simulation_roster({2}));
  EXPECT_TRUE(verifier.verify(got.back(), channels::kHeartbeat, ex.now()).ok());
}

}  // namespace
}  // namespace aerie
