#include "agent/control/loop_timing.hpp"

#include <algorithm>
#include <cmath>

namespace aerie::control {

void LoopTiming::tick(Clock::time_point at) {
  ++ticks_;
  if (last_) gaps_ms_.push_back(std::chrono::duration<float, std::milli>(at - *last_).count());
  last_ = at;
}

LoopTiming::Summary LoopTiming::summary(double stall_factor) const {
  Summary s;
  s.ticks = ticks_;
  if (gaps_ms_.empty()) return s;
  std::vector<float> g = gaps_ms_;
  std::sort(g.begin(), g.end());
  // Nearest rank: the smallest gap with at least q of all gaps at or below it.
  const auto rank = [&](double q) {
    const auto n = static_cast<double>(g.size());
    const auto i = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n))) - 1;
    return static_cast<double>(g[std::min(i, g.size() - 1)]);
  };
  s.median_ms = rank(0.5);
  s.p99_ms = rank(0.99);
  s.max_ms = g.back();
  const double limit = stall_factor * s.median_ms;
  s.stalls = static_cast<std::uint64_t>(
      g.end() - std::upper_bound(g.begin(), g.end(), static_cast<float>(limit)));
  return s;
}

}  // namespace aerie::control
