// Executor of a process that follows the simulated clock of another process (aerie-sim) in a
// multi-process software-in-the-loop run. Its now() is the newest simulated time it has been
// told of: every sim_clock_t.sim_utime on the clock channel that the simulator signed (verified
// against the roster; others are refused and counted in refused()), and every sensor stamp a
// backend (hal::RemoteHal) passes to advance_to(). Its timers fire when that time passes them, in
// order of (due time, scheduling order) exactly as on the LockstepExecutor, each with now() equal
// to its due time; so nodes (a 100 Hz control loop, a 1 Hz status) run unchanged and their ticks
// fall on exact multiples of their period in simulated time. Simulated time never goes backwards:
// older stamps are ignored (counted in stale()). aerie-sim's sim_clock_t.sim_utime is the world's
// time after its last completed physics step, up to one step (2.5 ms) behind the sensor stamps,
// so while sensors flow most clock messages are stale here; they drive processes without a HAL.
//
// Underneath, a driver executor (the process's RealtimeExecutor, which runs the LCM bus) delivers
// the bus messages; every timer reaction of this executor runs inside one of the driver's
// reactions, on the driver's thread. Nothing here sleeps or reads the wall clock: when the
// simulator stops publishing, simulated time (and every timer) stops with it.
//
// Before the first simulated time arrives now() is Time{} and no timer fires; timers created in
// that phase count from the first simulated time seen (a timer due d after construction fires d
// after the first sim_clock_t), so nodes can be created before the simulator is up.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"

namespace aerie {

class SimClockExecutor final : public Executor {
 public:
  // Follows the sim_clock_t messages on AERIE_SIM_CLOCK that the simulator of `roster` signed.
  // Their stamps are checked against this clock once it runs (none before the first).
  // @pre driver and bus outlive this executor; the bus dispatches its messages on `driver`
  //      (LcmBus::attach(driver), or an InProcessBus on it).
  SimClockExecutor(Executor& driver, Bus& bus, const Roster& roster);
  ~SimClockExecutor() override;
  SimClockExecutor(const SimClockExecutor&) = delete;
  SimClockExecutor& operator=(const SimClockExecutor&) = delete;

  // The newest simulated time seen (Time{} before the first); during a timer reaction, the
  // timer's due time.
  Time now() const override;
  [[nodiscard]] TimerHandle after(Duration delay, Task task) override;
  [[nodiscard]] TimerHandle every(Duration period, Task task, Duration first) override;
  using Executor::every;
  // From a reaction of this executor: runs after that reaction, before simulated time moves on.
  // From anywhere else (another thread too): posted to the driver, runs at the then current time.
  void post(Task task) override;
  // Stops the driver (its run() returns after the reaction in progress) and this executor at
  // once: no further timer runs and time does not advance until the driver runs again.
  void stop() override;

  // Moves simulated time forward to `t`: runs every timer due at or before t (and what they post),
  // then sets now() to t. A t not after now() changes nothing (counted in stale() when earlier).
  // Must be called on the driver's thread, not from inside one of this executor's reactions
  // (then it is ignored: time cannot jump in the middle of a reaction).
  void advance_to(Time t);

  bool synced() const { return synced_; }
  // The first simulated time seen (Time{} before it).
  Time first_time() const { return offset_; }
  // The speed factor the simulator reports (sim_clock_t.rate; 0 before the first clock message).
  double rate() const { return rate_; }
  bool paused() const { return paused_; }
  std::uint64_t clock_messages() const { return clock_messages_; }
  // Clock messages refused: unsigned, not from the simulator, tampered, replayed, or too far
  // from this clock.
  std::uint64_t refused() const { return refused_; }
  // Times handed to advance_to (clock messages included) that were older than now().
  std::uint64_t stale() const { return stale_; }
  // Timer and posted-task reactions run so far.
  std::uint64_t reactions() const { return reactions_; }

 protected:
  void cancel(std::uint64_t id) override;

 private:
  Executor& driver_;
  // Timers live on a lockstep executor whose clock counts from the first simulated time seen:
  // now() = offset_ + inner_.now().
  LockstepExecutor inner_;
  Time offset_{};
  bool synced_ = false;
  double rate_ = 0;
  bool paused_ = false;
  bool stopping_ = false;
  std::uint64_t clock_messages_ = 0, stale_ = 0, reactions_ = 0, refused_ = 0;
  Verifier verifier_;
  // The thread running an advance_to() right now (default id: none).
  std::atomic<std::thread::id> advancing_{};
  Subscription clock_sub_;
};

}  // namespace aerie
