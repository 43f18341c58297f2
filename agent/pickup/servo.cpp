#include "agent/pickup/servo.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace aerie::pickup {
namespace {

using P = ServoPhase;
using E = ServoEvent;

constexpr std::array<ServoTransition, 10> kTable = {{
    {P::kAlign, E::kCentred, P::kDescend},
    {P::kDescend, E::kOffCentre, P::kAlign},
    {P::kDescend, E::kContact, P::kLift},
    {P::kDescend, E::kStalled, P::kLift},
    {P::kLift, E::kHeld, P::kPicked},
    {P::kLift, E::kEmpty, P::kAlign},
    {P::kAlign, E::kGiveUp, P::kFailed},
    {P::kDescend, E::kGiveUp, P::kFailed},
    {P::kLift, E::kGiveUp, P::kFailed},
    {P::kPicked, E::kHeld, P::kPicked},
}};

constexpr bool unique_rows() {
  for (std::size_t i = 0; i < kTable.size(); ++i)
    for (std::size_t j = i + 1; j < kTable.size(); ++j)
      if (kTable[i].from == kTable[j].from && kTable[i].event == kTable[j].event) return false;
  return true;
}
static_assert(unique_rows(), "two rows for one (phase, event)");

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

// x moved towards goal by at most `rate` per second over `t` seconds, and its rate.
std::pair<double, double> towards(double x, double goal, double rate, double t) {
  const double gap = goal - x;
  const double step = rate * t;
  if (std::abs(gap) <= step) return {goal, 0.0};
  return {x + std::copysign(step, gap), std::copysign(rate, gap)};
}

}  // namespace

std::span<const ServoTransition> Servo::table() { return kTable; }

Servo::Servo(ServoConfig config, double altitude_m, Time now, const estimation::Estimate& est)
    : c_(config), altitude_m_(altitude_m), start_(now), last_(now) {
  for (double v :
       {c_.pad_offset_m + 1, c_.cone_half_angle_deg, c_.ball_radius_m, c_.ball_height_m,
        c_.max_relative_speed_mps, c_.abort_radius_m, c_.approach_speed_mps, c_.descent_speed_mps,
        c_.contact_speed_mps, c_.lift_speed_mps, c_.altitude_tolerance_m})
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument("servo: speeds, radii, heights and the cone must be > 0");
  if (!(c_.cone_half_angle_deg < 89)) throw std::invalid_argument("servo: cone angle >= 89 deg");
  yaw_ = yaw_of(est.orientation);
  const Eigen::Vector3d pad =
      est.position - est.orientation * Eigen::Vector3d(0, 0, c_.pad_offset_m);
  ref_xy_ = pad.head<2>();
  ref_z_ = pad.z();
}

void Servo::fire(ServoEvent e, std::string reason) {
  for (const ServoTransition& t : kTable) {
    if (t.from != phase_ || t.event != e) continue;
    phase_ = t.to;
    if (phase_ == P::kFailed) reason_ = std::move(reason);
    magnet_ = phase_ == P::kDescend || phase_ == P::kLift || phase_ == P::kPicked;
    stalled_since_.reset();
    return;
  }
}

ServoPhase Servo::update(Time now, const estimation::Estimate& est,
                         const std::optional<ServoTarget>& target, bool contact, Duration step,
                         int n) {
  const double dt = std::max(0.0, to_seconds(now - last_));
  last_ = now;
  // The pad and the body-from-pad offset at the current attitude.
  const Eigen::Vector3d lever = est.orientation * Eigen::Vector3d(0, 0, c_.pad_offset_m);
  const Eigen::Vector3d pad = est.position - lever;
  const double pad_altitude = altitude_m_ - c_.pad_offset_m;

  // The target predicted to now.
  std::optional<Eigen::Vector3d> tp;
  Eigen::Vector2d tv = Eigen::Vector2d::Zero();
  if (target) {
    tv = target->velocity;
    tp = target->position;
    tp->head<2>() += tv * to_seconds(now - target->stamp);
  }
  const bool lost = !target || now - target->seen > c_.lost_after;

  if (!done()) {
    if (phase_ != P::kLift && now - start_ > c_.timeout) fire(E::kGiveUp, "time-out");
    if ((phase_ == P::kAlign || phase_ == P::kDescend) && lost) fire(E::kGiveUp, "target lost");
  }

  double z_goal = ref_z_, z_rate = c_.descent_speed_mps;
  Eigen::Vector2d xy_goal = ref_xy_, xy_velocity = Eigen::Vector2d::Zero();
  bool follow = false;
  if (tp && (phase_ == P::kAlign || phase_ == P::kDescend)) {
    const double offset = (pad.head<2>() - tp->head<2>()).norm();
    const double height = pad.z() - tp->z();
    const double rel_speed = (est.velocity.head<2>() - tv).norm();
    if (phase_ == P::kAlign) {
      if (offset < c_.ball_radius_m &&
          std::abs(height - c_.ball_height_m) < c_.ball_height_tolerance_m &&
          rel_speed < c_.max_relative_speed_mps)
        fire(E::kCentred);
    } else if (contact) {
      touched_ = true;
      contact_offset_ = offset;
      fire(E::kContact);
    } else if (offset > c_.abort_radius_m) {
      fire(E::kOffCentre);
    } else if (c_.lift_on_stalled_descent && std::abs(est.velocity.z()) < c_.stall_speed_mps &&
               ref_z_ < pad.z() - c_.press_m / 2) {
      if (!stalled_since_) stalled_since_ = now;
      if (now - *stalled_since_ >= c_.stall_for) fire(E::kStalled);
    } else {
      stalled_since_.reset();
    }
    if (phase_ == P::kAlign) {
      const double cone = offset / std::tan(c_.cone_half_angle_deg * 3.14159265358979 / 180);
      z_goal = tp->z() + std::clamp(std::max(c_.ball_height_m, cone), 0.0,
                                    std::max(c_.ball_height_m, pad_altitude - tp->z()));
      z_rate = z_goal > ref_z_ ? c_.lift_speed_mps : c_.descent_speed_mps;
      follow = true;
    } else if (phase_ == P::kDescend) {
      z_goal = tp->z() - c_.press_m;
      z_rate = c_.contact_speed_mps;
      follow = true;
    }
    if (follow) {
      xy_goal = tp->head<2>();
      xy_velocity = tv;
    }
  }
  if (phase_ == P::kLift && !lifting_) lift_from_z_ = pad.z();
  lifting_ = phase_ == P::kLift;
  if (phase_ == P::kLift) {
    if (contact && !touched_) {
      touched_ = true;
      if (tp) contact_offset_ = (pad.head<2>() - tp->head<2>()).norm();
    }
    z_goal = pad_altitude;
    z_rate = c_.lift_speed_mps;
    const bool up = std::abs(est.position.z() - altitude_m_) < c_.altitude_tolerance_m;
    const bool clear = pad.z() - lift_from_z_ > c_.hold_check_height_m;
    if (up && contact) {
      fire(E::kHeld);
    } else if (!contact && (up || clear)) {
      if (++lifts_ > c_.retries) {
        fire(E::kGiveUp, "not held after the lift");
      } else {
        fire(E::kEmpty);
      }
    }
  }
  if (phase_ == P::kPicked || phase_ == P::kFailed) {
    z_goal = ref_z_;
    xy_velocity.setZero();
    follow = false;
  }

  // Advance the reference state: it moves with the target and closes the gap at the approach
  // speed; the height moves towards its goal at the phase's rate.
  if (follow) {
    ref_xy_ += xy_velocity * dt;
    const Eigen::Vector2d gap = xy_goal - ref_xy_;
    const double max_step = c_.approach_speed_mps * dt;
    ref_xy_ += gap.norm() <= max_step ? gap : Eigen::Vector2d(gap.normalized() * max_step);
  }
  ref_z_ = towards(ref_z_, z_goal, z_rate, dt).first;

  // The horizon, for the body origin (pad reference plus the lever at the current attitude).
  horizon_.clear();
  const double h = to_seconds(step);
  const Eigen::Vector2d gap = xy_goal - ref_xy_;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    navigation::Setpoint sp;
    sp.stamp = now + from_seconds(t);
    sp.yaw = yaw_;
    Eigen::Vector2d xy = ref_xy_, v = Eigen::Vector2d::Zero();
    if (follow) {
      xy += xy_velocity * t;
      v = xy_velocity;
      const double reach = c_.approach_speed_mps * t;
      if (gap.norm() > reach) {
        xy += gap.normalized() * reach;
        v += gap.normalized() * c_.approach_speed_mps;
      } else {
        xy += gap;
      }
    }
    const auto [z, vz] = towards(ref_z_, z_goal, z_rate, t);
    sp.position = Eigen::Vector3d(xy.x(), xy.y(), z) + lever;
    sp.velocity = Eigen::Vector3d(v.x(), v.y(), vz);
    horizon_.push_back(sp);
  }
  return phase_;
}

}  // namespace aerie::pickup
