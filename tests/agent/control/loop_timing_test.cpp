// LoopTiming: gaps between ticks, their median, 99th percentile (nearest rank) and maximum, and
// the stalls (gaps longer than a multiple of the median), on ticks at given wall times.
#include "agent/control/loop_timing.hpp"

#include <gtest/gtest.h>

namespace aerie::control {
namespace {

using namespace std::chrono_literals;
using Clock = LoopTiming::Clock;

TEST(LoopTiming, NoGapsBeforeTheSecondTick) {
  LoopTiming t;
  EXPECT_EQ(t.summary().ticks, 0u);
  t.tick(Clock::time_point{} + 1s);
  const LoopTiming::Summary s = t.summary();
  EXPECT_EQ(s.ticks, 1u);
  EXPECT_EQ(s.median_ms, 0);
  EXPECT_EQ(s.max_ms, 0);
  EXPECT_EQ(s.stalls, 0u);
}

TEST(LoopTiming, AHeldUpLoopShowsOneLongGapAndItsCatchUp) {
  LoopTiming t;
  Clock::time_point at{};
  // 200 regular 10 ms ticks, then the thread is held 80 ms and the loop catches up with 7 ticks
  // 1 ms apart, then regular again.
  for (int i = 0; i < 200; ++i) t.tick(at += 10ms);
  t.tick(at += 80ms);
  for (int i = 0; i < 7; ++i) t.tick(at += 1ms);
  for (int i = 0; i < 100; ++i) t.tick(at += 10ms);
  const LoopTiming::Summary s = t.summary();
  EXPECT_EQ(s.ticks, 308u);
  EXPECT_FLOAT_EQ(s.median_ms, 10);
  EXPECT_FLOAT_EQ(s.p99_ms, 10);  // 1 gap of 307 is above the 99th percentile
  EXPECT_FLOAT_EQ(s.max_ms, 80);
  EXPECT_EQ(s.stalls, 1u);  // the 80 ms gap is > 5 x 10 ms
  EXPECT_EQ(t.summary(10).stalls, 0u);
}

TEST(LoopTiming, NearestRankPercentile) {
  LoopTiming t;
  Clock::time_point at{};
  t.tick(at);
  for (int ms = 1; ms <= 100; ++ms) t.tick(at += std::chrono::milliseconds(ms));  // gaps 1..100
  const LoopTiming::Summary s = t.summary();
  EXPECT_FLOAT_EQ(s.median_ms, 50);
  EXPECT_FLOAT_EQ(s.p99_ms, 99);
  EXPECT_FLOAT_EQ(s.max_ms, 100);
  EXPECT_EQ(s.stalls, 0u);
}

}  // namespace
}  // namespace aerie::control
