#include "agent/navigation/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace aerie::navigation {
namespace {

void require_finite(const Eigen::Vector3d& v, const char* what) {
  if (!v.allFinite())
    throw std::invalid_argument(std::string("Navigator: ") + what + " is not finite");
}

void require_finite(double x, const char* what) {
  if (!std::isfinite(x))
    throw std::invalid_argument(std::string("Navigator: ") + what + " is not finite");
}

void require_positive(double x, const char* what) {
  if (!(std::isfinite(x) && x > 0))
    throw std::invalid_argument(std::string("Navigator: config.") + what +
                                " must be finite and > 0, is " + std::to_string(x));
}

// Non-finite yaw other than NaN (the "keep" marker) is an error.
void require_yaw(double yaw, const char* what) {
  if (std::isinf(yaw)) throw std::invalid_argument(std::string("Navigator: ") + what + " is inf");
}

}  // namespace

Navigator::Navigator(NavigatorConfig config) : config_(config) {
  require_positive(config_.speed, "speed");
  require_positive(config_.acceleration, "acceleration");
  require_positive(config_.climb_speed, "climb_speed");
  require_positive(config_.descent_speed, "descent_speed");
  require_positive(config_.arrival_radius, "arrival_radius");
  require_positive(config_.arrival_speed, "arrival_speed");
  require_positive(config_.pass_radius, "pass_radius");
  require_positive(config_.touchdown_height, "touchdown_height");
}

Navigator::Leg Navigator::make_leg(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                   double speed, double yaw, Arrival arrival) const {
  Leg leg;
  leg.from = from;
  leg.to = to;
  leg.yaw = yaw;
  leg.arrival = arrival;
  leg.ramp = ramp_profile((to - from).norm(), speed, config_.acceleration);
  return leg;
}

Setpoint Navigator::sample(const Leg& leg, Time stamp, double tau) {
  Setpoint sp;
  sp.stamp = stamp;
  sp.yaw = leg.yaw;
  if (leg.ramp.length <= 0 || tau >= leg.ramp.duration) {
    sp.position = leg.to;
    return sp;
  }
  if (tau <= 0) {
    sp.position = leg.from;
    return sp;
  }
  const RampState r = ramp_state(leg.ramp, tau);
  const Eigen::Vector3d u = (leg.to - leg.from) / leg.ramp.length;
  sp.position = leg.from + std::clamp(r.distance, 0.0, leg.ramp.length) * u;
  sp.velocity = r.speed * u;
  sp.acceleration = r.acceleration * u;
  return sp;
}

void Navigator::start(Phase phase, Time now, std::vector<Leg> legs) {
  phase_ = phase;
  legs_ = std::move(legs);
  active_ = 0;
  active_start_ = now;
  arrived_ = false;
  arrived_at_ = now;
  complete_ = legs_.empty();
  last_update_ = now;
}

void Navigator::takeoff(Time now, const Eigen::Vector3d& from, double altitude_m, double yaw,
                        std::optional<double> climb_speed) {
  require_finite(from, "takeoff start position");
  require_finite(altitude_m, "takeoff altitude");
  require_yaw(yaw, "takeoff yaw");
  if (climb_speed && !(std::isfinite(*climb_speed) && *climb_speed > 0))
    throw std::invalid_argument("Navigator: takeoff climb speed must be finite and > 0");
  if (std::isnan(yaw)) yaw = setpoint(now).yaw;
  const Eigen::Vector3d top(from.x(), from.y(), altitude_m);
  start(Phase::kTakeoff, now,
        {make_leg(from, top, climb_speed.value_or(config_.climb_speed), yaw, Arrival::kStop)});
}

void Navigator::fly_path(Time now, const Eigen::Vector3d& from, std::vector<PathWaypoint> path,
                         std::size_t start_index) {
  require_finite(from, "path start position");
  if (start_index > path.size())
    throw std::invalid_argument("Navigator: path start index " + std::to_string(start_index) +
                                " > path size " + std::to_string(path.size()));
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string at = "path[" + std::to_string(i) + "]";
    if (!path[i].position.allFinite())
      throw std::invalid_argument("Navigator: " + at + ".position is not finite");
    if (std::isinf(path[i].yaw)) throw std::invalid_argument("Navigator: " + at + ".yaw is inf");
    if (!std::isfinite(path[i].speed) || path[i].speed < 0)
      throw std::invalid_argument("Navigator: " + at + ".speed must be finite and >= 0");
  }
  double yaw = setpoint(now).yaw;
  std::vector<Leg> legs;
  Eigen::Vector3d p = from;
  for (std::size_t i = start_index; i < path.size(); ++i) {
    const PathWaypoint& w = path[i];
    if (!std::isnan(w.yaw)) yaw = w.yaw;
    const double v = w.speed > 0 ? std::min(w.speed, config_.speed) : config_.speed;
    legs.push_back(
        make_leg(p, w.position, v, yaw, i + 1 < path.size() ? Arrival::kPass : Arrival::kStop));
    legs.back().waypoint = i;
    p = w.position;
  }
  const bool empty = legs.empty();
  if (empty) legs.push_back(make_leg(from, from, config_.speed, yaw, Arrival::kStop));
  path_ = std::move(path);
  path_index_ = start_index;
  has_path_ = true;
  start(Phase::kPath, now, std::move(legs));
  complete_ = empty;
}

void Navigator::resume(Time now, const Eigen::Vector3d& from) {
  require_finite(from, "resume position");
  if (!has_path_) return;
  std::vector<PathWaypoint> path = path_;
  fly_path(now, from, std::move(path), path_index_);
}

void Navigator::go_to(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  require_finite(from, "go_to start position");
  require_finite(to, "go_to target");
  const double yaw = setpoint(now).yaw;
  start(Phase::kGoTo, now, {make_leg(from, to, config_.speed, yaw, Arrival::kStop)});
}

void Navigator::hold(Time now, const Eigen::Vector3d& at) {
  require_finite(at, "hold position");
  const double yaw = setpoint(now).yaw;
  start(Phase::kHold, now, {make_leg(at, at, config_.speed, yaw, Arrival::kNever)});
}

void Navigator::land(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& at) {
  require_finite(from, "land start position");
  require_finite(at, "landing point");
  const double yaw = setpoint(now).yaw;
  std::vector<Leg> legs;
  const Eigen::Vector3d above(at.x(), at.y(), from.z());
  Eigen::Vector3d p = from;
  if ((above - from).norm() > config_.arrival_radius) {
    legs.push_back(make_leg(from, above, config_.speed, yaw, Arrival::kStop));
    p = above;
  }
  legs.push_back(make_leg(p, at, config_.descent_speed, yaw, Arrival::kTouchdown));
  start(Phase::kLand, now, std::move(legs));
}

bool Navigator::arrived(const Leg& leg, const Eigen::Vector3d& p, const Eigen::Vector3d& v) const {
  switch (leg.arrival) {
    case Arrival::kPass:
      return (p - leg.to).norm() <= config_.pass_radius;
    case Arrival::kStop:
      return (p - leg.to).norm() <= config_.arrival_radius && v.norm() < config_.arrival_speed;
    case Arrival::kTouchdown:
      return p.z() - leg.to.z() < config_.touchdown_height && v.norm() < config_.arrival_speed;
    case Arrival::kNever:
      return false;
  }
  return false;
}

void Navigator::update(Time now, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  require_finite(position, "estimated position");
  require_finite(velocity, "estimated velocity");
  if (now < last_update_) return;  // stale: time never runs backwards here
  last_update_ = now;
  if (legs_.empty() || complete_) return;
  for (;;) {
    const Leg& leg = legs_[active_];
    if (!arrived_ && arrived(leg, position, velocity)) {
      arrived_ = true;
      arrived_at_ = now;
      // Touchdown ends the landing at once (the ground may be higher than the reference).
      if (leg.arrival == Arrival::kTouchdown) {
        complete_ = true;
        phase_ = Phase::kLanded;
        return;
      }
    }
    if (!arrived_) return;
    const Time end = std::max(active_start_ + from_seconds(leg.ramp.duration), arrived_at_);
    if (end > now) return;
    if (active_ + 1 == legs_.size()) {
      complete_ = true;
      if (phase_ == Phase::kPath) path_index_ = path_.size();
      return;
    }
    ++active_;
    active_start_ = end;
    arrived_ = false;
    if (phase_ == Phase::kPath) path_index_ = legs_[active_].waypoint;
  }
}

Time Navigator::next_start() const {
  const Time end = active_start_ + from_seconds(legs_[active_].ramp.duration);
  return std::max(end, arrived_ ? arrived_at_ : last_update_);
}

Setpoint Navigator::setpoint(Time t) const {
  if (legs_.empty()) {
    Setpoint sp;
    sp.stamp = t;
    return sp;
  }
  if (complete_) {
    Setpoint sp = sample(legs_.back(), t, std::numeric_limits<double>::infinity());
    return sp;
  }
  Time leg_start = active_start_;
  for (std::size_t k = active_; k < legs_.size(); ++k) {
    const Leg& leg = legs_[k];
    if (k > active_) {
      const Time start = k == active_ + 1 ? next_start() : leg_start;
      // Waiting at the previous leg's end.
      if (t < start) return sample(legs_[k - 1], t, std::numeric_limits<double>::infinity());
      leg_start = start;
    }
    const double tau = to_seconds(t - leg_start);
    if (tau < leg.ramp.duration || k + 1 == legs_.size()) return sample(leg, t, tau);
    leg_start += from_seconds(leg.ramp.duration);
  }
  return sample(legs_.back(), t, std::numeric_limits<double>::infinity());
}

std::vector<Setpoint> Navigator::horizon(Time now, Duration step, int n) const {
  if (n < 0) throw std::invalid_argument("Navigator: horizon length must be >= 0");
  if (n > 1 && step <= Duration::zero())
    throw std::invalid_argument("Navigator: horizon step must be > 0");
  std::vector<Setpoint> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back(setpoint(now + i * step));
  return out;
}

Phase Navigator::phase() const { return phase_; }

bool Navigator::done() const { return complete_ && phase_ != Phase::kHold; }

std::size_t Navigator::waypoint_index() const { return path_index_; }

std::size_t Navigator::waypoint_count() const { return path_.size(); }

}  // namespace aerie::navigation
