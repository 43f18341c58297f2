// The simulator's side of a multi-process run: a LockstepExecutor (the simulated clock, on which
// the world, its sensors and the publishers run) advanced by a RealtimeExecutor (the wall clock,
// which runs the LCM bus and sockets) so that simulated time runs `rate` times as fast as the
// wall: every `tick` of wall time one reaction runs the simulated events due by then. Bus
// messages arrive between those reactions, so whatever they change (commands) takes effect at the
// simulated instant between two simulated events, never in the middle of one.
//
// rate 0 runs as fast as possible: one reaction after another, each `max_chunk` of simulated
// time, with the wall executor's I/O served in between.
//
// Back-pressure: while the `hold` predicate (set with hold_while()) answers true, simulated time
// does not advance (the wall executor keeps serving I/O, asking again every `tick`); when it
// answers false again the schedule restarts from that moment, so held time is neither caught up
// nor counted as lag. The simulator holds while an agent process lags its clock
// (sim/agent_lag.hpp), so a machine that cannot carry the requested rate runs slower instead of
// leaving its agents behind; with rate 0 the run goes as fast as its slowest follower.
//
// When the CPU cannot keep up, the simulation runs behind its schedule: each reaction runs at
// most `max_chunk` of simulated time so I/O is still served, and once the simulation is more
// than `max_lag` of wall time behind (rate x max_lag of simulated time), the schedule is reset to
// now (the lost time is counted in
// dropped_time(); the achieved rate is then below the requested one).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "protocol/lockstep_executor.hpp"
#include "protocol/realtime_executor.hpp"

namespace aerie {

class PacedLockstep {
 public:
  struct Options {
    Duration tick = std::chrono::milliseconds(1);        // [wall] between reactions
    Duration max_chunk = std::chrono::milliseconds(50);  // [sim] per reaction, at most
    Duration max_lag = std::chrono::milliseconds(500);   // [wall] behind schedule before a reset
  };

  // Starts pacing at once: simulated time sim.now() corresponds to the wall time of the call.
  // @param rate simulated seconds per wall second, >= 0 (0: as fast as possible).
  // @pre sim and wall outlive the pacer. @throws std::invalid_argument for rate < 0 or a
  //      non-positive tick or max_chunk.
  PacedLockstep(LockstepExecutor& sim, RealtimeExecutor& wall, double rate, Options options);
  PacedLockstep(LockstepExecutor& sim, RealtimeExecutor& wall, double rate)
      : PacedLockstep(sim, wall, rate, Options{}) {}
  ~PacedLockstep();
  PacedLockstep(const PacedLockstep&) = delete;
  PacedLockstep& operator=(const PacedLockstep&) = delete;

  double rate() const { return rate_; }
  // Simulated seconds per wall second since the start.
  double achieved_rate() const;
  Duration simulated() const { return sim_.now() - sim_start_; }
  Duration wall_elapsed() const;
  // [sim] the largest lag behind schedule seen at the end of a reaction (0 for rate 0).
  Duration max_lag() const { return max_lag_seen_; }
  // [sim] schedule time given up by resets (see above), and how many resets.
  Duration dropped_time() const { return dropped_; }
  std::uint64_t resets() const { return resets_; }
  std::uint64_t events() const { return events_; }
  // Back-pressure (see above). @pre called before the wall executor runs, or on its thread.
  void hold_while(std::function<bool()> hold) { hold_ = std::move(hold); }
  bool holding() const { return holding_; }
  // How many holds began, and the wall time spent holding (the current hold included).
  std::uint64_t holds() const { return holds_; }
  Duration held() const;
  // Called on the wall thread when a hold begins and when it ends.
  std::function<void(bool holding)> on_hold_change;
  // Makes the simulated clock stop at `t` (the pacer stops advancing it there).
  void stop_at(Time t) { stop_at_ = t; }
  // Called once when the simulated clock reaches stop_at().
  std::function<void()> on_stop;

 private:
  using Steady = std::chrono::steady_clock;
  void react();
  // True while held; begins and ends holds.
  bool check_hold();
  void react_later();

  LockstepExecutor& sim_;
  RealtimeExecutor& wall_;
  double rate_;
  Options options_;
  Time sim_start_;
  Steady::time_point wall_start_;
  // The schedule: simulated time anchor_sim_ at wall time anchor_wall_ (moved by resets).
  Time anchor_sim_;
  Steady::time_point anchor_wall_;
  Duration max_lag_seen_{}, dropped_{};
  std::uint64_t resets_ = 0, events_ = 0, holds_ = 0;
  std::function<bool()> hold_;
  bool holding_ = false;
  Steady::time_point hold_start_;
  Steady::duration held_{};
  TimerHandle hold_timer_;
  std::optional<Time> stop_at_;
  bool stopped_ = false;
  TimerHandle timer_;
  std::shared_ptr<bool> alive_;
};

}  // namespace aerie
