#include "agent/control/collision_avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aerie::control {
namespace {

Eigen::Vector2d cap(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector2d(v * (limit / n)) : v;
}

}  // namespace

CollisionAvoidance::CollisionAvoidance(AvoidanceConfig config) : cfg_(config) {}

void CollisionAvoidance::observe(int id, Time stamp, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& velocity) {
  auto it = obstacles_.find(id);
  if (it != obstacles_.end() && it->second.stamp > stamp) return;  // out of order
  obstacles_[id] = Obstacle{stamp, position, velocity};
}

double CollisionAvoidance::nearest(Time now, const Eigen::Vector3d& position) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [id, ob] : obstacles_) {
    const double age = to_seconds(now - ob.stamp);
    if (age > cfg_.obstacle_timeout_s) continue;
    best = std::min(best, (position - (ob.position + ob.velocity * age)).norm());
  }
  return best;
}

navigation::Setpoint CollisionAvoidance::adjust(Time now, const Eigen::Vector3d& position,
                                                const Eigen::Vector3d& velocity,
                                                const navigation::Setpoint& reference) {
  (void)velocity;  // the candidate is the intended velocity; see the header
  const double dt = last_ ? std::clamp(to_seconds(now - *last_), 0.0, 0.1) : 0.0;
  last_ = now;
  const double safe = cfg_.min_distance + cfg_.margin;
  const Eigen::Vector2d p = position.head<2>();
  const Eigen::Vector2d v_ref = reference.velocity.head<2>();
  Eigen::Vector2d v_c = v_ref - cfg_.return_gain * o_;

  Eigen::Vector2d change = Eigen::Vector2d::Zero();
  bool conflict = false;
  for (auto it = obstacles_.begin(); it != obstacles_.end();) {
    const Obstacle& ob = it->second;
    const double age = to_seconds(now - ob.stamp);
    if (age > cfg_.obstacle_timeout_s) {
      it = obstacles_.erase(it);
      continue;
    }
    ++it;
    const Eigen::Vector3d q = ob.position + ob.velocity * age;
    if (std::abs(position.z() - q.z()) > safe) continue;
    const Eigen::Vector2d r = p - q.head<2>();
    const Eigen::Vector2d w = v_c - ob.velocity.head<2>();
    const double d = r.norm();
    const double w2 = w.squaredNorm();
    const double t_star = w2 > 1e-6 ? std::clamp(-r.dot(w) / w2, 0.0, cfg_.lookahead_s) : 0.0;
    const Eigen::Vector2d m = r + w * t_star;
    if (m.norm() < safe) {
      conflict = true;
      Eigen::Vector2d biased = m;
      if (w2 > 1e-4) biased += cfg_.right_bias * Eigen::Vector2d(w.y(), -w.x()) / std::sqrt(w2);
      Eigen::Vector2d n;
      if (biased.norm() > 1e-6)
        n = biased.normalized();
      else if (d > 1e-6)
        n = r / d;
      else
        n = Eigen::Vector2d::UnitX();
      const double shift = safe - m.dot(n);
      change += n * (shift / std::max(t_star, cfg_.min_time_s));
    }
    if (d < safe && d > 1e-6) {
      conflict = true;
      change +=
          r / d * cfg_.repulsion_gain * (safe - d) / std::max(d - cfg_.min_distance + 0.1, 0.05);
    }
  }
  v_c += cfg_.responsibility * change;

  // Safety net: the closing speed on every obstacle stays below what braking at brake_accel
  // can stop before min_distance + brake_buffer.
  for (const auto& [id, ob] : obstacles_) {
    const double age = to_seconds(now - ob.stamp);
    const Eigen::Vector3d q = ob.position + ob.velocity * age;
    if (std::abs(position.z() - q.z()) > safe) continue;
    const Eigen::Vector2d r = p - q.head<2>();
    const double d = r.norm();
    if (d < 1e-6) continue;
    const Eigen::Vector2d rh = r / d;
    const double closing = -(v_c - ob.velocity.head<2>()).dot(rh);
    const double room = std::max(0.0, d - cfg_.min_distance - cfg_.brake_buffer);
    const double allowed = std::sqrt(2 * cfg_.brake_accel * room);
    if (closing > allowed) {
      conflict = true;
      v_c += rh * (closing - allowed) * cfg_.responsibility;
    }
  }

  const Eigen::Vector2d rate_target = cap(v_c - v_ref, cfg_.max_speed);
  if (dt > 0) {
    o_accel_ =
        cap((rate_target - o_rate_) / std::max(cfg_.rate_time_constant_s, dt), cfg_.max_accel);
    o_rate_ = cap(o_rate_ + o_accel_ * dt, cfg_.max_speed);
    o_ += o_rate_ * dt;
  } else {
    o_accel_.setZero();
  }
  if (!conflict && o_.norm() < 0.01 && o_rate_.norm() < 0.01) {
    o_.setZero();
    o_rate_.setZero();
    o_accel_.setZero();
    active_ = false;
    return reference;
  }
  active_ = true;
  navigation::Setpoint out = reference;
  out.position.head<2>() += o_;
  out.velocity.head<2>() += o_rate_;
  out.acceleration.head<2>() += o_accel_;
  return out;
}

std::vector<navigation::Setpoint> CollisionAvoidance::adjust(
    Time now, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
    std::span<const navigation::Setpoint> reference) {
  if (reference.empty()) throw std::invalid_argument("CollisionAvoidance: empty reference");
  std::vector<navigation::Setpoint> out(reference.begin(), reference.end());
  out[0] = adjust(now, position, velocity, reference[0]);
  if (!active_) return out;
  for (std::size_t k = 1; k < out.size(); ++k) {
    const double tau = std::max(0.0, to_seconds(out[k].stamp - now));
    out[k].position.head<2>() += o_ + o_rate_ * tau;
    out[k].velocity.head<2>() += o_rate_;
  }
  return out;
}

}  // namespace aerie::control
