#include "protocol/message_io.hpp"

#include <gtest/gtest.h>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

TEST(MessageIo, PublisherStampsHeaderAndSubscriberDecodes) {
  LockstepExecutor ex(Time{} + 100s);
  InProcessBus bus(ex);
  Publisher<aerie_msgs::odometry_t> pub(bus, ex, std::string(channels::kOdometry), 3);
  std::vector<aerie_msgs::odometry_t> got;
  auto sub =
      subscribe<aerie_msgs::odometry_t>(bus, std::string(channels::kOdometry),
                                        [&](const aerie_msgs::odometry_t& m, std::string_view ch) {
                                          EXPECT_EQ(ch, channels::kOdometry);
                                          got.push_back(m);
                                        });
  aerie_msgs::odometry_t m{};
  m.agent_id = 3;
  m.position.x = 1.5;
  m.orientation[0] = 1;
  auto t = ex.every(
      200ms, [&] { pub.publish(m); }, 0ms);
  ex.run_for(1s);
  ASSERT_EQ(got.size(), 6u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header.seq, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(got[i].header.sender, 3);
    EXPECT_EQ(got[i].header.utime, to_utime(Time{} + 100s + i * 200ms));
    EXPECT_DOUBLE_EQ(got[i].position.x, 1.5);
  }
}

TEST(MessageIo, UndecodableBytesAreCountedNotDelivered) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  DropCounter drops;
  int n = 0;
  auto sub = subscribe<aerie_msgs::odometry_t>(
      bus, "X", [&](const aerie_msgs::odometry_t&, std::string_view) { ++n; }, &drops);
  const std::vector<std::uint8_t> junk{1, 2, 3};
  bus.publish("X", junk);
  aerie_msgs::command_t other{};
  bus.publish("X", encode(other));  // a different type on the channel
  ex.run();
  EXPECT_EQ(n, 0);
  EXPECT_EQ(drops.undecodable, 2u);
}

TEST(MessageIo, SignedSubscriptionPassesOnlyAuthenticCommands) {
  LockstepExecutor ex(Time{} + 1000s);
  InProcessBus bus(ex);
  Signer signer(aerie_msgs::header_t::GROUND_STATION,
                simulation_key(aerie_msgs::header_t::GROUND_STATION));
  Verifier verifier(simulation_roster({}));
  const std::string cmd(channels::kCommand);
  Publisher<aerie_msgs::command_t> signed_pub(bus, ex, cmd, 1000, &signer);
  Publisher<aerie_msgs::command_t> unsigned_pub(bus, ex, cmd, 1001);
  DropCounter drops;
  std::vector<std::int64_t> ids;
  std::vector<std::uint8_t> captured;
  auto spy = bus.subscribe(cmd, [&](const BusMessage& m) {
    if (captured.empty()) captured.assign(m.data.begin(), m.data.end());
  });
  auto sub = subscribe_signed<aerie_msgs::command_t>(
      bus, cmd, verifier, ex,
      [&](const aerie_msgs::command_t& c, std::string_view) { ids.push_back(c.command_id); },
      &drops);
  aerie_msgs::command_t c{};
  c.target = 2;
  c.command_id = 1;
  signed_pub.publish(c);
  c.command_id = 2;
  unsigned_pub.publish(c);
  ex.run();
  bus.publish(cmd, captured);  // replay of command 1
  ex.run();
  c.command_id = 3;
  signed_pub.publish(c);
  ex.run();
  EXPECT_EQ(ids, (std::vector<std::int64_t>{1, 3}));
  EXPECT_EQ(drops.unauthenticated, 2u);
}

TEST(MessageIo, SignedPublisherCountsSequencePerTypeAcrossChannels) {
  LockstepExecutor ex(Time{} + 1000s);
  InProcessBus bus(ex);
  Signer signer(aerie_msgs::header_t::GROUND_STATION,
                simulation_key(aerie_msgs::header_t::GROUND_STATION));
  Publisher<aerie_msgs::mission_t> to1(bus, ex, channels::mission(1), 1000, &signer);
  Publisher<aerie_msgs::mission_t> to2(bus, ex, channels::mission(2), 1000, &signer);
  aerie_msgs::mission_t m{};
  to1.publish(m);
  to2.publish(m);
  EXPECT_EQ(m.header.seq, 2);
  to1.publish(m);
  EXPECT_EQ(m.header.seq, 3);
  EXPECT_THROW(Publisher<aerie_msgs::mission_t>(bus, ex, channels::mission(1), 1, &signer),
               std::invalid_argument);
}

}  // namespace
}  // namespace aerie
