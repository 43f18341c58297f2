#include "protocol/lockstep_executor.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace aerie {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> run_mixed_rates() {
  LockstepExecutor ex;
  std::vector<std::string> log;
  auto a = ex.every(10ms, [&] { log.push_back(fmt::format("a{}", to_utime(ex.now()))); });
  auto b = ex.every(33ms, [&] { log.push_back(fmt::format("b{}", to_utime(ex.now()))); });
  auto c = ex.every(
      5ms, [&] { log.push_back(fmt::format("c{}", to_utime(ex.now()))); }, 0ms);
  auto once = ex.after(66ms, [&] {
    log.push_back("once");
    ex.post([&] { log.push_back("posted"); });
  });
  ex.run_for(1s);
  return log;
}

TEST(LockstepExecutor, TimersOfDifferentRatesRunInTheSameOrderEveryRun) {
  const auto first = run_mixed_rates();
  ASSERT_EQ(first.size(), 100u + 30u + 201u + 2u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(run_mixed_rates(), first);
}

TEST(LockstepExecutor, TiesRunInSchedulingOrder) {
  LockstepExecutor ex;
  std::string order;
  auto x = ex.after(10ms, [&] { order += 'x'; });
  auto y = ex.after(10ms, [&] { order += 'y'; });
  ex.post([&] { order += 'p'; });
  auto z = ex.after(10ms, [&] { order += 'z'; });
  ex.run();
  EXPECT_EQ(order, "pxyz");
}

TEST(LockstepExecutor, TenSimulatedMinutesOfA100HzTimerWithoutSleeping) {
  LockstepExecutor ex;
  std::int64_t ticks = 0;
  Time last{};
  auto t = ex.every(10ms, [&] {
    ++ticks;
    last = ex.now();
  });
  const auto wall0 = std::chrono::steady_clock::now();
  ex.run_for(10min);
  const auto wall = std::chrono::steady_clock::now() - wall0;
  EXPECT_EQ(ticks, 60000);
  EXPECT_EQ(last, Time{} + 10min);
  EXPECT_EQ(ex.now(), Time{} + 10min);
  // 600 s of simulated time: an executor that slept would take 600 s. The speed itself is
  // measured in bench/ (protocol_bench); this only proves time is not waited for.
  EXPECT_LT(wall, 60s);
}

TEST(LockstepExecutor, PeriodicTicksDoNotDrift) {
  LockstepExecutor ex(Time{} + 5s);
  std::vector<Time> at;
  auto t = ex.every(
      3ms, [&] { at.push_back(ex.now()); }, 1ms);
  ex.run_for(100ms);
  ASSERT_EQ(at.size(), 34u);
  for (std::size_t i = 0; i < at.size(); ++i) EXPECT_EQ(at[i], Time{} + 5s + 1ms + i * 3ms);
}

TEST(LockstepExecutor, CancelledTimersDoNotRun) {
  LockstepExecutor ex;
  int runs = 0;
  TimerHandle h = ex.after(5ms, [&] { ++runs; });
  h.reset();
  TimerHandle p = ex.every(1ms, [&] {
    if (++runs == 3) p.reset();  // a periodic task may cancel itself
  });
  ex.run_for(50ms);
  EXPECT_EQ(runs, 3);
  EXPECT_EQ(ex.pending(), 0u);
}

TEST(LockstepExecutor, HandleGoingOutOfScopeCancels) {
  LockstepExecutor ex;
  int runs = 0;
  {
    auto h = ex.every(1ms, [&] { ++runs; });
  }
  ex.run_for(10ms);
  EXPECT_EQ(runs, 0);
}

TEST(LockstepExecutor, RunUntilStopsAtTheBoundaryAndStopStops) {
  LockstepExecutor ex;
  int runs = 0;
  auto t = ex.every(10ms, [&] {
    if (++runs == 7) ex.stop();
  });
  ex.run_until(Time{} + 35ms);
  EXPECT_EQ(runs, 3);
  EXPECT_EQ(ex.now(), Time{} + 35ms);
  EXPECT_EQ(ex.next_event_time(), Time{} + 40ms);
  ex.run();
  EXPECT_EQ(runs, 7);
  EXPECT_EQ(ex.now(), Time{} + 70ms);
}

TEST(LockstepExecutor, RejectsNonPositivePeriods) {
  LockstepExecutor ex;
  EXPECT_THROW((void)ex.every(0ms, [] {}), std::invalid_argument);
}

}  // namespace
}  // namespace aerie
