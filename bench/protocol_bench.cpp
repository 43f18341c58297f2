// Runtime costs every node pays: encoding, decoding, and the lockstep executor's event rate (the
// ceiling of a simulation's real-time factor). Signing and verification: signing_bench.
#include <benchmark/benchmark.h>

#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"

namespace {

using namespace std::chrono_literals;

aerie_msgs::mission_t mission(int waypoints) {
  aerie_msgs::mission_t m{};
  m.num_waypoints = waypoints;
  m.waypoints.resize(static_cast<std::size_t>(waypoints));
  return m;
}

void BM_EncodeOdometry(benchmark::State& state) {
  aerie_msgs::odometry_t m{};
  for (auto _ : state) benchmark::DoNotOptimize(aerie::encode(m));
}
BENCHMARK(BM_EncodeOdometry);

void BM_DecodeOdometry(benchmark::State& state) {
  const auto bytes = aerie::encode(aerie_msgs::odometry_t{});
  for (auto _ : state) benchmark::DoNotOptimize(aerie::decode<aerie_msgs::odometry_t>(bytes));
}
BENCHMARK(BM_DecodeOdometry);

void BM_EncodeMission(benchmark::State& state) {
  const auto m = mission(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(aerie::encode(m));
}
BENCHMARK(BM_EncodeMission)->Arg(100)->Arg(1000);

// Events per second of the lockstep executor: 100 timers at mixed rates.
void BM_LockstepTimers(benchmark::State& state) {
  for (auto _ : state) {
    aerie::LockstepExecutor ex;
    std::int64_t n = 0;
    std::vector<aerie::TimerHandle> timers;
    for (int i = 0; i < 100; ++i)
      timers.push_back(ex.every(std::chrono::milliseconds(1 + i % 10), [&] { ++n; }));
    ex.run_for(10s);
    benchmark::DoNotOptimize(n);
    state.counters["events"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  }
}
BENCHMARK(BM_LockstepTimers)->Unit(benchmark::kMillisecond);

// Messages per second through the in-process bus on the lockstep executor.
void BM_InProcessBus(benchmark::State& state) {
  aerie::LockstepExecutor ex;
  aerie::InProcessBus bus(ex);
  std::int64_t got = 0;
  auto s1 = bus.subscribe("ODOM", [&](const aerie::BusMessage&) { ++got; });
  auto s2 = bus.subscribe("OD.*", [&](const aerie::BusMessage&) { ++got; });
  const auto bytes = aerie::encode(aerie_msgs::odometry_t{});
  for (auto _ : state) {
    bus.publish("ODOM", bytes);
    ex.run();
  }
  state.SetItemsProcessed(got);
}
BENCHMARK(BM_InProcessBus);

}  // namespace

BENCHMARK_MAIN();
