// Time types shared by every node. One clock type for real and simulated time: a node never
// knows which one drives it.
#pragma once

#include <chrono>
#include <cstdint>

namespace aerie {

// Span of time, nanosecond resolution.
using Duration = std::chrono::nanoseconds;

// A point in time on the executor's clock: the Unix epoch based wall clock in real-time runs, the
// simulated clock (which starts at a configured epoch) in simulated runs.
using Time = std::chrono::time_point<std::chrono::system_clock, Duration>;

// [us] since the epoch, the unit of every message's header.utime.
constexpr std::int64_t to_utime(Time t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count();
}

constexpr Time from_utime(std::int64_t utime) { return Time{std::chrono::microseconds{utime}}; }

// [s] as a double, for arithmetic in SI units.
constexpr double to_seconds(Duration d) { return std::chrono::duration<double>(d).count(); }

constexpr Duration from_seconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

}  // namespace aerie
