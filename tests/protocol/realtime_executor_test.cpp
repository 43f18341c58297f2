#include "protocol/realtime_executor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace aerie {
namespace {

using namespace std::chrono_literals;

TEST(RealtimeExecutor, RunsTimersAndPostedTasksOnTheWallClock) {
  RealtimeExecutor ex;
  int ticks = 0;
  bool once = false;
  const Time start = ex.now();
  auto t = ex.every(10ms, [&] {
    if (++ticks == 5) ex.stop();
  });
  auto o = ex.after(1ms, [&] { once = true; });
  ex.run();
  EXPECT_EQ(ticks, 5);
  EXPECT_TRUE(once);
  EXPECT_GE(ex.now() - start, 50ms);
}

TEST(RealtimeExecutor, PostFromAnotherThread) {
  RealtimeExecutor ex;
  bool ran = false;
  std::thread other([&] {
    ex.post([&] {
      ran = true;
      ex.stop();
    });
  });
  ex.run_for(5s);
  other.join();
  EXPECT_TRUE(ran);
}

TEST(RealtimeExecutor, CancelledTimerDoesNotRun) {
  RealtimeExecutor ex;
  int runs = 0;
  TimerHandle h = ex.after(5ms, [&] { ++runs; });
  TimerHandle p;
  p = ex.every(1ms, [&] {
    if (++runs == 3) p.reset();
  });
  h.reset();
  ex.run_for(60ms);
  EXPECT_EQ(runs, 3);
}

TEST(RealtimeExecutor, NowIsUnixTime) {
  RealtimeExecutor ex;
  const auto sys = std::chrono::system_clock::now();
  EXPECT_LT(std::chrono::abs(ex.now() - sys), 1s);
}

}  // namespace
}  // namespace aerie
