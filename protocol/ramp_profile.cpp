#include "protocol/ramp_profile.hpp"

#include <cmath>

namespace aerie {

RampProfile ramp_profile(double length, double speed, double acceleration) {
  RampProfile p;
  p.acceleration = acceleration;
  if (!(length > 0)) return p;
  p.length = length;
  const double t_acc = speed / acceleration;
  const double d_acc = speed * t_acc / 2;
  if (length < 2 * d_acc) {
    p.ramp_time = std::sqrt(length / acceleration);
    p.peak_speed = acceleration * p.ramp_time;
    p.duration = 2 * p.ramp_time;
  } else {
    p.ramp_time = t_acc;
    p.peak_speed = speed;
    p.duration = 2 * t_acc + (length - 2 * d_acc) / speed;
  }
  return p;
}

RampState ramp_state(const RampProfile& p, double tau) {
  if (p.length <= 0 || tau >= p.duration) return {p.length, 0, 0};
  if (tau <= 0) return {};
  const double a = p.acceleration, ta = p.ramp_time, v = p.peak_speed;
  if (tau < ta) return {a * tau * tau / 2, a * tau, a};
  if (tau <= p.duration - ta) return {v * ta / 2 + v * (tau - ta), v, 0};
  const double r = p.duration - tau;
  return {p.length - a * r * r / 2, a * r, -a};
}

}  // namespace aerie
