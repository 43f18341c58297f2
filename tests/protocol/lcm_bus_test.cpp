#include "protocol/lcm_bus.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <chrono>
#include <string>
#include <vector>

#include "aerie_msgs/odometry_t.hpp"
#include "protocol/child_process.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/protocol/sample_messages.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

#define SKIP_WITHOUT_UDPM()                                           \
  if (!test::udpm_skip_reason().empty()) {                            \
    GTEST_SKIP() << "udpm unavailable: " << test::udpm_skip_reason(); \
  }

TEST(LcmBus, DeliversToEverySubscriberInOneProcess) {
  SKIP_WITHOUT_UDPM();
  LcmBus bus(test::udpm_url(7611));
  std::vector<std::string> a, b;
  auto sa = bus.subscribe("AERIE_T_.*", [&](const BusMessage& m) { a.emplace_back(m.channel); });
  auto sb = bus.subscribe("AERIE_T_ONE", [&](const BusMessage& m) { b.emplace_back(m.channel); });
  const std::vector<std::uint8_t> data{1, 2, 3};
  for (int i = 0; i < 10; ++i) {
    bus.publish("AERIE_T_ONE", data);
    bus.publish("AERIE_T_TWO", data);
  }
  for (int i = 0; i < 50 && (a.size() < 20 || b.size() < 10); ++i) bus.handle(20ms);
  EXPECT_EQ(a.size(), 20u);
  EXPECT_EQ(b.size(), 10u);
}

TEST(LcmBus, CarriesMessagesBetweenTwoProcesses) {
  SKIP_WITHOUT_UDPM();
  const std::string url = test::udpm_url(7612);
  constexpr int kCount = 300;
  RealtimeExecutor ex;
  LcmBus bus(url);
  bus.attach(ex);

  test::Rng rng(5);
  std::vector<std::vector<std::uint8_t>> sent;
  for (int i = 0; i < kCount; ++i) {
    auto m = test::sample<aerie_msgs::odometry_t>(rng);
    m.header.seq = i + 1;
    // Random bytes in every field, within what the typed subscription's content check admits.
    m.agent_id = 1 + i % 3;
    m.position = {std::fmod(m.position.x, 100), std::fmod(m.position.y, 100), 5};
    double norm = 0;
    for (double q : m.orientation) norm += q * q;
    norm = std::sqrt(norm);
    for (double& q : m.orientation) q = norm > 0 ? q / norm : 0;
    if (norm == 0) m.orientation[0] = 1;
    m.velocity = {std::fmod(m.velocity.x, 10), std::fmod(m.velocity.y, 10), 0};
    m.angular_velocity = {std::fmod(m.angular_velocity.x, 1), 0, 0};
    for (int k = 0; k < 6; ++k) {
      m.pose_covariance[k * 7] = std::abs(m.pose_covariance[k * 7]);
      m.twist_covariance[k * 7] = std::abs(m.twist_covariance[k * 7]);
    }
    ASSERT_EQ(check_message(m), "") << "sample " << i;
    sent.push_back(encode(m));
  }
  std::vector<std::vector<std::uint8_t>> first, second;
  bool peer_ready = false;
  auto ready = bus.subscribe("READY", [&](const BusMessage&) {
    if (peer_ready) return;
    peer_ready = true;
    for (const auto& bytes : sent) bus.publish("PING", bytes);
  });
  auto s1 = bus.subscribe("PONG", [&](const BusMessage& m) {
    first.emplace_back(m.data.begin(), m.data.end());
    if (first.size() == sent.size() && second.size() == sent.size()) ex.stop();
  });
  auto s2 = subscribe<aerie_msgs::odometry_t>(
      bus, "PONG", [&](const aerie_msgs::odometry_t& m, std::string_view) {
        second.push_back(encode(m));
        if (first.size() == sent.size() && second.size() == sent.size()) ex.stop();
      });

  ChildProcess peer({std::string(AERIE_BIN_DIR) + "/aerie-test-bus-peer", "--url", url, "--count",
                     std::to_string(kCount), "--timeout", "30"});
  ex.run_for(30s);
  ASSERT_TRUE(peer_ready) << "the peer process never announced itself";
  ASSERT_EQ(first.size(), sent.size());
  ASSERT_EQ(second.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_TRUE(first[i] == sent[i]) << "raw subscriber, message " << i << " differs";
    EXPECT_TRUE(second[i] == sent[i]) << "typed subscriber, message " << i << " differs";
  }
  EXPECT_EQ(peer.wait_for(5s), 0);
}

TEST(LcmBus, UnsubscribingInsideAHandlerIsSafe) {
  SKIP_WITHOUT_UDPM();
  LcmBus bus(test::udpm_url(7613));
  int n = 0;
  Subscription s;
  s = bus.subscribe("X", [&](const BusMessage&) {
    ++n;
    s.reset();
  });
  const std::uint8_t b = 0;
  for (int i = 0; i < 5; ++i) bus.publish("X", std::span(&b, 1));
  bus.handle(200ms);
  EXPECT_EQ(n, 1);
}

TEST(LcmBus, OtherUrlsWork) {
  LcmBus bus("memq://");
  int n = 0;
  auto s = bus.subscribe("M", [&](const BusMessage& m) { n += static_cast<int>(m.data.size()); });
  const std::vector<std::uint8_t> d(100, 7);
  bus.publish("M", d);
  bus.handle(50ms);
  EXPECT_EQ(n, 100);
}

// A process that receives without pause (here a handler that publishes the next message each
// time) still runs its timers, sockets and signal handlers: an attached bus dispatches a bounded
// batch per reaction, so the timer below fires while the flood goes on, not after it.
TEST(LcmBus, AFloodDoesNotStarveTheExecutor) {
  RealtimeExecutor ex;
  LcmBus bus("memq://");
  bus.attach(ex);
  constexpr int kFlood = 200000;
  int handled = 0;
  int handled_when_timer_fired = -1;
  const std::uint8_t b = 0;
  auto s = bus.subscribe("FLOOD", [&](const BusMessage&) {
    if (++handled < kFlood) bus.publish("FLOOD", std::span(&b, 1));
  });
  const TimerHandle t = ex.after(1ms, [&] {
    handled_when_timer_fired = handled;
    ex.stop();
  });
  bus.publish("FLOOD", std::span(&b, 1));
  ex.run_for(60s);
  EXPECT_GE(handled_when_timer_fired, 0) << "the timer did not fire";
  EXPECT_LT(handled_when_timer_fired, kFlood) << "the timer waited for the whole flood";
}

TEST(LcmBus, BadUrlIsAClearError) {
  try {
    LcmBus bus("nosuchprovider://x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchprovider://x"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerie
