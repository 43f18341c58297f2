#include "protocol/paced_lockstep.hpp"

#include <algorithm>
#include <stdexcept>

namespace aerie {

PacedLockstep::PacedLockstep(LockstepExecutor& sim, RealtimeExecutor& wall, double rate,
                             Options options)
    : sim_(sim),
      wall_(wall),
      rate_(rate),
      options_(options),
      sim_start_(sim.now()),
      wall_start_(Steady::now()),
      anchor_sim_(sim_start_),
      anchor_wall_(wall_start_),
      alive_(std::make_shared<bool>(true)) {
  if (!(rate >= 0)) throw std::invalid_argument("PacedLockstep: rate must be >= 0");
  if (options.tick <= Duration::zero() || options.max_chunk <= Duration::zero())
    throw std::invalid_argument("PacedLockstep: tick and max_chunk must be positive");
  if (rate_ > 0) {
    timer_ = wall_.every(
        options_.tick, [this] { react(); }, Duration::zero());
  } else {
    wall_.post([this, alive = std::weak_ptr<bool>(alive_)] {
      if (alive.lock()) react();
    });
  }
}

PacedLockstep::~PacedLockstep() = default;

Duration PacedLockstep::wall_elapsed() const {
  return std::chrono::duration_cast<Duration>(Steady::now() - wall_start_);
}

double PacedLockstep::achieved_rate() const {
  const double wall = to_seconds(wall_elapsed());
  return wall > 0 ? to_seconds(simulated()) / wall : 0.0;
}

Duration PacedLockstep::held() const {
  Steady::duration d = held_;
  if (holding_) d += Steady::now() - hold_start_;
  return std::chrono::duration_cast<Duration>(d);
}

bool PacedLockstep::check_hold() {
  const bool hold = hold_ && hold_();
  if (hold == holding_) return hold;
  holding_ = hold;
  const auto now = Steady::now();
  if (hold) {
    ++holds_;
    hold_start_ = now;
  } else {
    held_ += now - hold_start_;
    anchor_sim_ = sim_.now();
    anchor_wall_ = now;
  }
  if (on_hold_change) on_hold_change(hold);
  return hold;
}

void PacedLockstep::react_later() {
  hold_timer_ = wall_.after(options_.tick, [this, alive = std::weak_ptr<bool>(alive_)] {
    if (alive.lock()) react();
  });
}

void PacedLockstep::react() {
  if (stopped_) return;
  if (check_hold()) {
    if (rate_ == 0) react_later();
    return;
  }
  Time target = sim_.now() + options_.max_chunk;
  if (rate_ > 0) {
    const auto wall = std::chrono::duration_cast<Duration>(Steady::now() - anchor_wall_);
    const Time scheduled = anchor_sim_ + std::chrono::duration_cast<Duration>(wall * rate_);
    target = std::min(target, scheduled);
    const Duration lag = scheduled - target;
    max_lag_seen_ = std::max(max_lag_seen_, lag);
    if (lag > std::chrono::duration_cast<Duration>(options_.max_lag * rate_)) {
      // Give up the time the simulation cannot catch up on: the schedule restarts at `target`.
      dropped_ += lag;
      ++resets_;
      anchor_sim_ = target;
      anchor_wall_ = Steady::now();
    }
  }
  if (stop_at_) target = std::min(target, *stop_at_);
  if (target > sim_.now()) events_ += sim_.run_until(target);
  if (stop_at_ && sim_.now() >= *stop_at_) {
    stopped_ = true;
    timer_.reset();
    if (on_stop) on_stop();
    return;
  }
  if (rate_ == 0) {
    wall_.post([this, alive = std::weak_ptr<bool>(alive_)] {
      if (alive.lock()) react();
    });
  }
}

}  // namespace aerie
