// The velocity ramp of a straight rest-to-rest move (../shared/data/MBZIRC.md, "Control"):
// accelerate at a to the cruise speed v, cruise, brake at a to rest; a triangle profile (never
// reaching v) when the move is too short:
//   t_acc = v / a;  d_acc = v t_acc / 2
//   d < 2 d_acc:  t = 2 sqrt(d / a)                 (peak speed a sqrt(d / a))
//   otherwise:    t = 2 t_acc + (d - 2 d_acc) / v
// The coverage planner predicts flight times with it and the on-board navigator flies it, so a
// plan's times are the times the MAVs take.
#pragma once

namespace aerie {

struct RampProfile {
  double length = 0;        // [m] distance moved, >= 0
  double acceleration = 0;  // [m/s^2] ramp (= braking) acceleration
  double peak_speed = 0;    // [m/s] the cruise speed, or the triangle's top
  double ramp_time = 0;     // [s] accelerating (= braking)
  double duration = 0;      // [s] the whole move
};

// The profile of moving `length` [m] at cruise speed `speed` [m/s] and acceleration
// `acceleration` [m/s^2]. A length <= 0 (or NaN) gives the zero profile (length 0, duration 0).
// @pre speed > 0, acceleration > 0 (not checked: callers validate their configuration).
RampProfile ramp_profile(double length, double speed, double acceleration);

// Distance along the move [m], speed [m/s] and acceleration [m/s^2] at `tau` [s] after its start.
struct RampState {
  double distance = 0;
  double speed = 0;
  double acceleration = 0;
};

// The state at `tau`: at rest at the start for tau <= 0, at rest at the end for
// tau >= duration (and for a zero profile).
RampState ramp_state(const RampProfile& profile, double tau);

}  // namespace aerie
