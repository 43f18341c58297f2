// FollowerLag: the simulator's measure of how far the processes following its clock run behind.
#include "sim/follower_lag.hpp"

#include <gtest/gtest.h>

namespace aerie::sim {
namespace {

using namespace std::chrono_literals;
const Time kT0 = from_utime(1'000'000'000);
const FollowerLag::Wall kW0{};

TEST(FollowerLag, NoLiveStreamNoLag) {
  FollowerLag lag;
  lag.observe("agent 1 commands", std::nullopt, 0ms, kW0);
  EXPECT_EQ(lag.update(kT0 + 10s, kW0), Duration::zero());
  EXPECT_FALSE(lag.behind(kT0 + 10s, kW0));
}

TEST(FollowerLag, TheSlowestStreamSetsTheLag) {
  FollowerLag lag({.max_lag = 100ms});
  lag.observe("agent 1 commands", kT0 + 990ms, 0ms, kW0);
  lag.observe("agent 2 commands", kT0 + 850ms, 0ms, kW0);
  lag.observe("agent 3 commands", std::nullopt, 0ms, kW0);  // on the ground
  EXPECT_EQ(lag.update(kT0 + 1s, kW0), 150ms);
  EXPECT_TRUE(lag.behind(kT0 + 1s, kW0));
  EXPECT_EQ(lag.max_lag(), 150ms);
  EXPECT_EQ(lag.max_lag_stream(), "agent 2 commands");
  EXPECT_EQ(lag.lagging_stream(), "agent 2 commands");
  lag.observe("agent 2 commands", kT0 + 960ms, 0ms, kW0 + 5ms);  // caught up
  EXPECT_EQ(lag.update(kT0 + 1s, kW0 + 5ms), 40ms);
  EXPECT_FALSE(lag.behind(kT0 + 1s, kW0 + 5ms));
  EXPECT_EQ(lag.max_lag(), 150ms);  // the largest stays
  EXPECT_EQ(lag.lagging_stream(), "agent 2 commands");
  lag.observe("agent 2 commands", kT0 + 1s, 0ms, kW0 + 6ms);
  lag.observe("agent 1 commands", kT0 + 1s, 0ms, kW0 + 6ms);
  EXPECT_EQ(lag.update(kT0 + 1s, kW0 + 6ms), Duration::zero());
  EXPECT_EQ(lag.lagging_stream(), "");
}

// A 1 s heartbeat stamped 0.9 s ago says nothing about a lag; one stamped 1.3 s ago means the
// follower is at least 0.3 s behind.
TEST(FollowerLag, APeriodicStreamLagsOnlyBeyondItsPeriod) {
  FollowerLag lag({.max_lag = 100ms});
  lag.observe("ground station 1000 heartbeats", kT0, 1s, kW0);
  EXPECT_EQ(lag.update(kT0 + 900ms, kW0), Duration::zero());
  EXPECT_FALSE(lag.behind(kT0 + 1050ms, kW0));
  EXPECT_EQ(lag.update(kT0 + 1300ms, kW0), 300ms);
  EXPECT_TRUE(lag.behind(kT0 + 1300ms, kW0));
}

TEST(FollowerLag, AStampAheadOfTheClockIsNoLag) {
  FollowerLag lag;
  lag.observe("agent 1 commands", kT0 + 2s, 0ms, kW0);
  EXPECT_EQ(lag.update(kT0 + 1s, kW0), Duration::zero());
}

TEST(FollowerLag, AStreamSilentForLongerThanTheBoundNoLongerHoldsTheWorld) {
  FollowerLag lag({.max_lag = 100ms, .silence = 2s});
  lag.observe("agent 1 commands", kT0, 0ms, kW0);
  EXPECT_TRUE(lag.behind(kT0 + 1s, kW0 + 1s));
  lag.observe("agent 1 commands", kT0, 0ms, kW0 + 1900ms);  // the same stamp: it has not moved
  EXPECT_TRUE(lag.behind(kT0 + 1s, kW0 + 1900ms));
  lag.observe("agent 1 commands", kT0, 0ms, kW0 + 2100ms);
  EXPECT_FALSE(lag.behind(kT0 + 1s, kW0 + 2100ms));
  EXPECT_EQ(lag.silences(), 1u);
  EXPECT_FALSE(lag.behind(kT0 + 1s, kW0 + 3s));
  EXPECT_EQ(lag.silences(), 1u);                                // counted once
  lag.observe("agent 1 commands", kT0 + 500ms, 0ms, kW0 + 3s);  // heard again
  EXPECT_TRUE(lag.behind(kT0 + 1s, kW0 + 3s));
}

TEST(FollowerLag, AFollowerThatKeptUpGoesQuietWithoutCountingAsASilence) {
  FollowerLag lag({.max_lag = 100ms, .silence = 2s});
  lag.observe("agent 1 heartbeats", kT0, 1s, kW0);
  EXPECT_FALSE(lag.behind(kT0 + 1s, kW0 + 3s));
  EXPECT_EQ(lag.silences(), 0u);
}

TEST(FollowerLag, RefusesNonPositiveBounds) {
  EXPECT_THROW(FollowerLag({.max_lag = Duration::zero()}), std::invalid_argument);
  EXPECT_THROW(FollowerLag({.max_lag = 1ms, .silence = {}}), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::sim
