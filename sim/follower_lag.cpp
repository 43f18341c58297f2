#include "sim/follower_lag.hpp"

#include <algorithm>
#include <stdexcept>

namespace aerie::sim {

FollowerLag::FollowerLag(Options options) : options_(options) {
  if (options_.max_lag <= Duration::zero() || options_.silence <= Wall::duration::zero())
    throw std::invalid_argument("FollowerLag: max_lag and silence must be positive");
}

void FollowerLag::observe(const std::string& name, std::optional<Time> newest, Duration period,
                          Wall wall_now) {
  Stream& s = streams_[name];
  if (newest != s.stamp) {
    s.moved = wall_now;
    s.silent = false;
  }
  s.stamp = newest;
  s.period = period;
}

Duration FollowerLag::update(Time sim_now, Wall wall_now) {
  Duration worst{};
  lagging_stream_.clear();
  for (auto& [name, s] : streams_) {
    if (!s.stamp || s.silent) continue;
    const Duration lag = std::max(Duration::zero(), sim_now - *s.stamp - s.period);
    if (wall_now - s.moved > options_.silence) {
      s.silent = true;
      if (lag > options_.max_lag) ++silences_;
      continue;
    }
    if (lag > worst) {
      worst = lag;
      lagging_stream_ = name;
    }
    if (lag > max_lag_) {
      max_lag_ = lag;
      max_lag_stream_ = name;
    }
  }
  return worst;
}

}  // namespace aerie::sim
