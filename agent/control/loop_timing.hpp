// The wall-clock regularity of a periodic loop on the executor (the agent's control loop): the
// gaps between successive ticks as they ran. On a SimClockExecutor every tick is exactly one
// period apart in simulated time whatever happens; in wall time a reaction that holds the thread
// (a camera frame drawn on it, a slow detection) shows as one long gap followed by a burst of
// short ones while the loop catches up on the simulated time that passed meanwhile. Measurement
// only: nothing reads it back into a decision, so a lockstep run stays deterministic.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

namespace aerie::control {

class LoopTiming {
 public:
  using Clock = std::chrono::steady_clock;

  struct Summary {
    std::uint64_t ticks = 0;  // ticks seen (one fewer gaps)
    double median_ms = 0;     // [ms] wall time between successive ticks
    double p99_ms = 0;        // [ms] 99th percentile (nearest rank)
    double max_ms = 0;        // [ms]
    // Gaps longer than `stall_factor` times the median (the loop held up), out of all gaps.
    std::uint64_t stalls = 0;
  };

  // One tick of the loop at wall time `at`. @pre `at` not before the previous tick's.
  void tick(Clock::time_point at);
  // @param stall_factor > 1.
  Summary summary(double stall_factor = 5) const;

 private:
  std::optional<Clock::time_point> last_;
  std::uint64_t ticks_ = 0;
  std::vector<float> gaps_ms_;
};

}  // namespace aerie::control
