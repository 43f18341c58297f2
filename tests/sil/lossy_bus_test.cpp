#include "sil/lossy_bus.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"

namespace aerie::sil {
namespace {

constexpr int kMessages = 4000;

// Publishes kMessages on `channel` through `publisher` and counts what a handler subscribed
// through `view` receives.
int received(LossyBus& view, Bus& publisher, LockstepExecutor& ex, const std::string& channel) {
  int n = 0;
  Subscription sub = view.subscribe(channel, [&n](const BusMessage&) { ++n; });
  const std::vector<std::uint8_t> bytes = {1, 2, 3};
  for (int i = 0; i < kMessages; ++i) publisher.publish(channel, bytes);
  ex.run_for(std::chrono::milliseconds(1));
  return n;
}

TEST(LossyBus, LosesNothingUntilALossIsSet) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  LossyBus view(bus, 7, "AERIE_SIM_");
  EXPECT_EQ(received(view, bus, ex, "AERIE_ODOMETRY"), kMessages);
  EXPECT_EQ(view.dropped(), 0u);
}

// Each delivery is lost on its own draw: about the set fraction, and the count of drops is what
// the handler missed.
TEST(LossyBus, LosesAboutTheSetFractionOfDeliveries) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  LossyBus view(bus, 7, "AERIE_SIM_");
  view.set_loss(0.3);
  const int n = received(view, bus, ex, "AERIE_ODOMETRY");
  // Binomial(4000, 0.7): mean 2800, standard deviation 29; 6 sigma either way.
  EXPECT_GT(n, 2800 - 174);
  EXPECT_LT(n, 2800 + 174);
  EXPECT_EQ(static_cast<int>(view.dropped()), kMessages - n);
  // What is published through the view reaches the inner bus's subscribers unchanged.
  int direct = 0;
  Subscription sub = bus.subscribe("AERIE_STATUS", [&direct](const BusMessage&) { ++direct; });
  const std::vector<std::uint8_t> bytes = {4};
  for (int i = 0; i < 100; ++i) view.publish("AERIE_STATUS", bytes);
  ex.run_for(std::chrono::milliseconds(1));
  EXPECT_EQ(direct, 100);
}

TEST(LossyBus, NeverLosesTheExemptChannels) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  LossyBus view(bus, 7, "AERIE_SIM_");
  view.set_loss(1.0);
  EXPECT_EQ(received(view, bus, ex, "AERIE_SIM_TRUTH"), kMessages);
  EXPECT_EQ(received(view, bus, ex, "AERIE_RTCM"), 0);
}

TEST(LossyBus, TheSameSeedLosesTheSameDeliveries) {
  const auto pattern = [](std::uint64_t seed) {
    LockstepExecutor ex;
    InProcessBus bus(ex);
    LossyBus view(bus, seed, "AERIE_SIM_");
    view.set_loss(0.5);
    std::vector<int> got;
    int i = 0;
    Subscription sub = view.subscribe("X", [&](const BusMessage&) { got.push_back(i); });
    const std::vector<std::uint8_t> bytes = {0};
    for (i = 0; i < 200; ++i) {
      bus.publish("X", bytes);
      ex.run_for(std::chrono::milliseconds(1));
    }
    return got;
  };
  EXPECT_EQ(pattern(3), pattern(3));
  EXPECT_NE(pattern(3), pattern(4));
}

}  // namespace
}  // namespace aerie::sil
