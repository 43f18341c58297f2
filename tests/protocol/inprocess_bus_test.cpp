#include "protocol/inprocess_bus.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "protocol/lockstep_executor.hpp"

namespace aerie {
namespace {

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }
std::string str(std::span<const std::uint8_t> d) { return {d.begin(), d.end()}; }

TEST(InProcessBus, DeliversToEverySubscriberWhosePatternMatches) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  std::vector<std::string> got;
  auto a = bus.subscribe("ODOM", [&](const BusMessage& m) { got.push_back("a:" + str(m.data)); });
  auto b =
      bus.subscribe("ODOM|STATUS", [&](const BusMessage& m) { got.push_back("b:" + str(m.data)); });
  auto c = bus.subscribe(
      "OD.*", [&](const BusMessage& m) { got.push_back("c:" + std::string(m.channel)); });
  auto d = bus.subscribe("OD", [&](const BusMessage&) { got.push_back("d"); });  // whole match only
  bus.publish("ODOM", bytes("1"));
  bus.publish("STATUS", bytes("2"));
  EXPECT_TRUE(got.empty()) << "delivery happens on the executor, not inside publish()";
  ex.run();
  EXPECT_EQ(got, (std::vector<std::string>{"a:1", "b:1", "c:ODOM", "b:2"}));
  EXPECT_EQ(bus.delivered(), 4u);
}

TEST(InProcessBus, UnsubscribedHandlersGetNothingEvenIfAlreadyQueued) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  int n = 0;
  Subscription s = bus.subscribe("X", [&](const BusMessage&) { ++n; });
  bus.publish("X", bytes("a"));
  s.reset();
  bus.publish("X", bytes("b"));
  ex.run();
  EXPECT_EQ(n, 0);
}

TEST(InProcessBus, HandlerMaySubscribeAndPublish) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  std::vector<std::string> got;
  Subscription later;
  auto s = bus.subscribe("PING", [&](const BusMessage& m) {
    later = bus.subscribe("PONG", [&](const BusMessage& p) { got.push_back(str(p.data)); });
    bus.publish("PONG", m.data);
  });
  bus.publish("PING", bytes("hello"));
  ex.run();
  EXPECT_EQ(got, (std::vector<std::string>{"hello"}));
}

TEST(InProcessBus, ThrowingHandlerDoesNotStopOthers) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  int n = 0;
  auto a = bus.subscribe("X", [&](const BusMessage&) { throw std::runtime_error("boom"); });
  auto b = bus.subscribe("X", [&](const BusMessage&) { ++n; });
  bus.publish("X", bytes("a"));
  ex.run();
  EXPECT_EQ(n, 1);
}

TEST(InProcessBus, BadPatternIsRefused) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  EXPECT_THROW((void)bus.subscribe("(", [](const BusMessage&) {}), std::invalid_argument);
}

}  // namespace
}  // namespace aerie
