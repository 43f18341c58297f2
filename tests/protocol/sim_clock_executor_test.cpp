// The executor that follows another process's simulated clock (SimClockExecutor), and the
// simulator's side that paces a lockstep clock by the wall (PacedLockstep).
#include "protocol/sim_clock_executor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/sim_clock_t.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/node_process.hpp"
#include "protocol/paced_lockstep.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

const Time kT0 = from_utime(1'700'000'000'000'000);  // a simulated clock far from zero

constexpr std::int32_t kSim = aerie_msgs::header_t::SIMULATOR;

// A clock source as aerie-sim's: signed sim_clock_t on AERIE_SIM_CLOCK stamped with the
// simulated time, delivered through `driver`.
struct Rig {
  LockstepExecutor driver;
  InProcessBus bus{driver};
  SimClockExecutor ex{driver, bus, simulation_roster({1})};
  Signer signer{kSim, simulation_key(kSim)};
  Publisher<aerie_msgs::sim_clock_t> clock{bus, driver, "AERIE_SIM_CLOCK", kSim, &signer};
  void tick(Time t, double rate = 5) {
    aerie_msgs::sim_clock_t m{};
    m.sim_utime = to_utime(t);
    m.rate = rate;
    clock.publish_at(m, t);
    driver.run();  // delivers it
  }
};

TEST(SimClockExecutor, FollowsOnlyTheSimulatorsSignedClock) {
  Rig r;
  r.tick(kT0);
  // Unsigned, signed by an agent, or stamped far ahead: refused, the clock stays.
  aerie_msgs::sim_clock_t m{};
  m.sim_utime = to_utime(kT0 + 1h);
  Publisher<aerie_msgs::sim_clock_t> unsigned_clock(r.bus, r.driver, "AERIE_SIM_CLOCK", kSim);
  unsigned_clock.publish_at(m, kT0 + 1h);
  const Signer agent(1, simulation_key(1));
  Publisher<aerie_msgs::sim_clock_t> agent_clock(r.bus, r.driver, "AERIE_SIM_CLOCK", 1, &agent);
  agent_clock.publish_at(m, kT0 + 1h);
  r.driver.run();
  r.tick(kT0 + 1h);
  EXPECT_EQ(r.ex.now(), kT0);
  EXPECT_EQ(r.ex.refused(), 3u);
  r.tick(kT0 + 10ms);
  EXPECT_EQ(r.ex.now(), kT0 + 10ms);
}

TEST(SimClockExecutor, FollowsTheClockMessages) {
  Rig r;
  EXPECT_FALSE(r.ex.synced());
  EXPECT_EQ(r.ex.now(), Time{});
  r.tick(kT0);
  EXPECT_TRUE(r.ex.synced());
  EXPECT_EQ(r.ex.now(), kT0);
  EXPECT_EQ(r.ex.first_time(), kT0);
  EXPECT_EQ(r.ex.rate(), 5);
  r.tick(kT0 + 10ms);
  EXPECT_EQ(r.ex.now(), kT0 + 10ms);
  r.tick(kT0 + 5ms);  // older: out of order, refused
  EXPECT_EQ(r.ex.now(), kT0 + 10ms);
  EXPECT_EQ(r.ex.refused(), 1u);
  EXPECT_EQ(r.ex.clock_messages(), 2u);
  r.ex.advance_to(kT0 + 5ms);  // an older sensor stamp: ignored
  EXPECT_EQ(r.ex.now(), kT0 + 10ms);
  EXPECT_EQ(r.ex.stale(), 1u);
}

TEST(SimClockExecutor, TimersCreatedBeforeTheFirstClockCountFromIt) {
  Rig r;
  std::vector<Time> at;
  auto t = r.ex.every(10ms, [&] { at.push_back(r.ex.now()); });
  r.driver.run_for(1s);  // wall time of the driver passes, simulated time does not
  EXPECT_TRUE(at.empty());
  r.tick(kT0);
  EXPECT_TRUE(at.empty());
  r.tick(kT0 + 35ms);
  EXPECT_EQ(at, (std::vector<Time>{kT0 + 10ms, kT0 + 20ms, kT0 + 30ms}));
  EXPECT_EQ(r.ex.now(), kT0 + 35ms);
}

TEST(SimClockExecutor, TimersFireAtExactMultiplesWhateverTheClockSteps) {
  Rig r;
  r.tick(kT0);
  std::vector<Time> control, status;
  auto c = r.ex.every(10ms, [&] { control.push_back(r.ex.now()); });
  auto s = r.ex.every(1s, [&] { status.push_back(r.ex.now()); });
  // Irregular clock steps, as a bus delivers them (some 3 ms, one 250 ms jump).
  Time t = kT0;
  for (int i = 0; i < 400; ++i) r.tick(t += 3ms);
  r.tick(t += 250ms);
  for (int i = 0; i < 300; ++i) r.tick(t += 7ms);
  const Duration span = t - kT0;
  ASSERT_EQ(control.size(), static_cast<std::size_t>(span / 10ms));
  for (std::size_t i = 0; i < control.size(); ++i)
    EXPECT_EQ(control[i], kT0 + 10ms * static_cast<int>(i + 1)) << i;
  ASSERT_EQ(status.size(), static_cast<std::size_t>(span / 1s));
  for (std::size_t i = 0; i < status.size(); ++i)
    EXPECT_EQ(status[i], kT0 + 1s * static_cast<int>(i + 1));
}

TEST(SimClockExecutor, SimultaneousTimersRunInSchedulingOrder) {
  Rig r;
  r.tick(kT0);
  std::string order;
  auto a = r.ex.every(20ms, [&] { order += 'a'; });
  auto b = r.ex.every(10ms, [&] { order += 'b'; });
  auto c = r.ex.after(20ms, [&] { order += 'c'; });
  auto d = r.ex.after(20ms, [&] { order += 'd'; });
  r.tick(kT0 + 40ms);
  // As on the LockstepExecutor, ties run in the order they were scheduled; a periodic timer's
  // next tick is scheduled when its previous one runs. At 10: b. At 20: a, c, d, then b (re-armed
  // at 10). At 30: b. At 40: a, b.
  EXPECT_EQ(order, "bacdbbab");
}

TEST(SimClockExecutor, AdvanceToRunsDueTimersFirstAndCancelWorks) {
  Rig r;
  r.ex.advance_to(kT0);  // e.g. a sensor stamp before any clock message
  EXPECT_TRUE(r.ex.synced());
  int fired = 0;
  auto keep = r.ex.every(5ms, [&] { ++fired; });
  auto gone = r.ex.every(5ms, [&] { fired += 100; });
  gone.reset();
  r.ex.advance_to(kT0 + 20ms);
  EXPECT_EQ(fired, 4);
  EXPECT_EQ(r.ex.now(), kT0 + 20ms);
  r.ex.advance_to(kT0 + 20ms);  // not later: nothing
  EXPECT_EQ(fired, 4);
  EXPECT_EQ(r.ex.stale(), 0u);
}

TEST(SimClockExecutor, PostFromAReactionRunsBeforeTimeMovesOn) {
  Rig r;
  r.tick(kT0);
  std::vector<std::pair<char, Time>> seen;
  auto t = r.ex.after(10ms, [&] { r.ex.post([&] { seen.emplace_back('p', r.ex.now()); }); });
  auto u = r.ex.after(20ms, [&] { seen.emplace_back('t', r.ex.now()); });
  r.tick(kT0 + 30ms);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], std::make_pair('p', kT0 + 10ms));
  EXPECT_EQ(seen[1], std::make_pair('t', kT0 + 20ms));
  // From outside a reaction it goes to the driver and runs at the then current time.
  bool ran = false;
  r.ex.post([&] { ran = r.ex.now() == kT0 + 30ms; });
  r.driver.run();
  EXPECT_TRUE(ran);
  EXPECT_EQ(r.ex.reactions(), 3u);
}

TEST(SimClockExecutor, ATimerMayCancelItselfAndStopStopsTheDriver) {
  Rig r;
  r.tick(kT0);
  int n = 0;
  TimerHandle h;
  h = r.ex.every(10ms, [&] {
    if (++n == 3) h.reset();
  });
  r.tick(kT0 + 100ms);
  EXPECT_EQ(n, 3);
  RealtimeExecutor wall;
  InProcessBus bus(wall);
  SimClockExecutor ex(wall, bus, simulation_roster({}));
  auto t = wall.after(1ms, [&] { ex.stop(); });
  wall.run_for(5s);  // returns at once through ex.stop()
  SUCCEED();
}

TEST(SimClockExecutor, RunsTheNodesOfADaemonInSimulatedTime) {
  // The clock messages come from the process itself here (memq:// is in-process LCM).
  int ticks = 0;
  std::vector<Time> at;
  const auto wall_start = std::chrono::steady_clock::now();
  const Signer signer(kSim, simulation_key(kSim));
  const int rc = run_sim_node_process(
      {"memq://", 10.0}, simulation_roster({}),
      [&](Bus& bus, SimClockExecutor& ex, RealtimeExecutor&) -> std::shared_ptr<void> {
        LockstepExecutor stamps(kT0);
        Publisher<aerie_msgs::sim_clock_t> clock(bus, stamps, "AERIE_SIM_CLOCK", kSim, &signer);
        for (int i = 0; i <= 100; ++i) {
          aerie_msgs::sim_clock_t m{};
          m.sim_utime = to_utime(kT0 + 10ms * i);
          clock.publish_at(m, kT0 + 10ms * i);
        }
        return std::make_shared<TimerHandle>(ex.every(10ms, [&] {
          at.push_back(ex.now());
          if (++ticks == 50) ex.stop();
        }));
      });
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(ticks, 50);
  ASSERT_EQ(at.size(), 50u);
  EXPECT_EQ(at.back(), kT0 + 500ms);
  EXPECT_LT(std::chrono::steady_clock::now() - wall_start, 5s);  // stopped by ex.stop()
}

TEST(PacedLockstep, RunsSimulatedTimeAtTheRequestedRate) {
  for (const double rate : {1.0, 5.0}) {
    RealtimeExecutor wall;
    LockstepExecutor sim(kT0);
    int ticks = 0;
    auto t = sim.every(5ms, [&] { ++ticks; });
    PacedLockstep pacer(sim, wall, rate);
    const auto wall_start = std::chrono::steady_clock::now();
    wall.run_for(from_seconds(0.4));
    const double wall_s = to_seconds(std::chrono::steady_clock::now() - wall_start);
    const double sim_s = to_seconds(sim.now() - kT0);
    // Never ahead of the schedule; behind it by at most what a process descheduled for 200 ms
    // of wall time on this shared machine misses (it catches up after that).
    EXPECT_LE(sim_s, rate * wall_s + 0.005 * rate) << rate;
    EXPECT_GE(sim_s, rate * (wall_s - 0.2)) << rate;
    EXPECT_NEAR(pacer.achieved_rate(), sim_s / wall_s, rate * 0.2) << rate;
    EXPECT_EQ(ticks, static_cast<int>((sim.now() - kT0) / 5ms)) << rate;
    EXPECT_EQ(pacer.resets(), 0u);
  }
}

TEST(PacedLockstep, AsFastAsPossibleStillServesTheWallExecutor) {
  RealtimeExecutor wall;
  LockstepExecutor sim(kT0);
  std::uint64_t ticks = 0;
  auto t = sim.every(1ms, [&] { ++ticks; });
  PacedLockstep pacer(sim, wall, 0);
  int wall_ticks = 0;
  auto w = wall.every(10ms, [&] { ++wall_ticks; });
  wall.run_for(from_seconds(0.3));
  EXPECT_GT(pacer.achieved_rate(), 5.0);  // 1 kHz of trivial events: far faster than real time
  EXPECT_GE(wall_ticks, 20);              // and wall timers still ran
  EXPECT_EQ(ticks, static_cast<std::uint64_t>((sim.now() - kT0) / 1ms));
}

TEST(PacedLockstep, StopsAtTheGivenSimulatedTime) {
  RealtimeExecutor wall;
  LockstepExecutor sim(kT0);
  PacedLockstep pacer(sim, wall, 20);
  bool stopped = false;
  pacer.stop_at(kT0 + 2s);
  pacer.on_stop = [&] {
    stopped = true;
    wall.stop();
  };
  wall.run_for(5s);
  EXPECT_TRUE(stopped);
  EXPECT_EQ(sim.now(), kT0 + 2s);
  EXPECT_LT(to_seconds(pacer.wall_elapsed()), 0.5);
}

TEST(PacedLockstep, FallsBehindAndResetsWhenTheSimulationIsTooSlow) {
  RealtimeExecutor wall;
  LockstepExecutor sim(kT0);
  // Each 10 ms of simulated time costs 10 ms of CPU: at rate 5 the simulation runs at about 1x.
  auto t = sim.every(10ms, [] {
    const auto until = std::chrono::steady_clock::now() + 10ms;
    while (std::chrono::steady_clock::now() < until) {
    }
  });
  PacedLockstep pacer(sim, wall, 5, {.max_lag = 50ms});
  wall.run_for(from_seconds(0.5));
  EXPECT_LT(pacer.achieved_rate(), 2.0);
  EXPECT_GT(pacer.resets(), 0u);
  EXPECT_GT(pacer.dropped_time(), 250ms);  // more than rate x max_lag
}

// Back-pressure: a follower at 5x behind a pacer asked for 20x (and for as fast as possible) is
// never more than the hold bound plus one reaction's chunk behind; the pacer holds instead of
// leaving it behind, and its schedule restarts after each hold (no resets, nothing dropped).
TEST(PacedLockstep, HoldsWhileAFollowerLagsAndNeverLeavesItBehind) {
  for (const double rate : {20.0, 0.0}) {
    RealtimeExecutor wall;
    LockstepExecutor sim(kT0);
    auto t = sim.every(1ms, [] {});
    Time follower = kT0;
    Duration worst{};
    auto f = wall.every(10ms, [&] {
      follower = std::min(sim.now(), follower + 50ms);
      worst = std::max(worst, sim.now() - follower);
    });
    PacedLockstep pacer(sim, wall, rate, {.max_chunk = 20ms});
    int changes = 0;
    pacer.on_hold_change = [&](bool) { ++changes; };
    pacer.hold_while([&] { return sim.now() - follower > 100ms; });
    wall.run_for(from_seconds(0.5));
    EXPECT_LE(worst, 100ms + 20ms) << rate;
    EXPECT_GT(sim.now() - kT0, 200ms) << rate;  // it still ran
    EXPECT_GT(pacer.holds(), 0u) << rate;
    EXPECT_GT(pacer.held(), Duration::zero()) << rate;
    EXPECT_GE(changes, 1) << rate;
    EXPECT_EQ(pacer.resets(), 0u) << rate;
  }
}

TEST(PacedLockstep, RefusesBadArguments) {
  RealtimeExecutor wall;
  LockstepExecutor sim;
  EXPECT_THROW(PacedLockstep(sim, wall, -1), std::invalid_argument);
  EXPECT_THROW(PacedLockstep(sim, wall, 1, {.tick = Duration::zero()}), std::invalid_argument);
}

}  // namespace
}  // namespace aerie
