// Minimum-jerk motion primitives in closed form, with their feasibility checks (Mueller, Hehn,
// D'Andrea, "A computationally efficient motion primitive for quadrocopter trajectory
// generation", IEEE T-RO 2015).
//
// Per enu axis the primitive is the quintic that minimises the mean squared jerk
// (1/T) integral_0^T j(t)^2 dt between a fully given start and end state (position, velocity,
// acceleration) in duration T:
//   j(t) = alpha t^2 / 2 + beta t + gamma,
//   [alpha beta gamma]' = 1/T^5 [[720, -360 T, 60 T^2], [-360 T, 168 T^2, -24 T^3],
//                                [60 T^2, -24 T^3, 3 T^4]] [dp dv da]'
//   with dp = pf - p0 - v0 T - a0 T^2 / 2, dv = vf - v0 - a0 T, da = af - a0;
//   cost J = gamma^2 + beta gamma T + beta^2 T^2 / 3 + alpha gamma T^2 / 3 + alpha beta T^3 / 4
//            + alpha^2 T^4 / 20 [m^2/s^6], summed over the axes.
//
// Input feasibility (the paper's recursive test, section V): the mass-normalised thrust
// f = |a + g e_z| must stay within [thrust_min, thrust_max], the tilt of a + g e_z from vertical
// within tilt_max, and the body rates |omega_xy| <= |j| / f within body_rate_max. On a section
// of the primitive each axis' extreme accelerations and jerks are exact (end points and the
// roots of the next derivative), which bounds f, the tilt and the rates from both sides: a
// section whose bounds all hold is feasible, one whose thrust provably leaves the range is
// infeasible, anything else is halved until sections are shorter than min_section_s
// (indeterminable: treated as infeasible by the planner).
// State feasibility: the speed |v| (per-section bound from the exact per-axis extremes, halved
// like the input test), the lowest altitude (exact: the roots of v_z) and the fastest descent
// (exact: the roots of a_z).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

#include "protocol/enum_names.hpp"

namespace aerie::landing {

// A full translational state in enu [m], [m/s], [m/s^2].
struct KinematicState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

struct InputLimits {
  double thrust_min_mps2 = 5.0;    // [m/s^2] mass-normalised collective thrust
  double thrust_max_mps2 = 20.0;   // [m/s^2]
  double tilt_max_rad = 0.30;      // [rad] of the thrust vector (the autopilot's 25 deg x gain)
  double body_rate_max_rps = 3.0;  // [rad/s] roll/pitch rate
  double min_section_s = 0.02;     // [s] the recursion stops here (indeterminable)
};

struct StateLimits {
  double speed_max_mps = 8.0;  // [m/s]
  double altitude_min_m = 0;   // [m] [enu z] the primitive never goes below this
  double descent_max_mps = std::numeric_limits<double>::infinity();  // [m/s] of -v_z
};

AERIE_ENUM(Feasibility, std::int8_t, kFeasible, kInfeasible, kIndeterminable);

// Polynomial in t with ascending coefficients c[0] + c[1] t + ... + c[5] t^5.
using Quintic = std::array<double, 6>;

// Real roots of the polynomial of degree <= 5 (ascending coefficients, the first `degree` + 1
// used) in [lo, hi], ascending, into `out`; returns how many (at most `degree`). Each monotone
// piece between the derivative's roots is bisected to 1e-12 of its length.
int roots_in(const double* c, int degree, double lo, double hi, double* out);

class MotionPrimitive {
 public:
  // @throws std::invalid_argument unless duration_s > 0 and finite and the states are finite.
  MotionPrimitive(const KinematicState& start, const KinematicState& end, double duration_s);

  double duration() const { return duration_; }
  // (1/T) integral of |jerk|^2 [m^2/s^6].
  double cost() const { return cost_; }

  // At t [s] in [0, duration] (clamped to it).
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;
  Eigen::Vector3d jerk(double t) const;
  KinematicState state(double t) const;

  Feasibility input_feasibility(const InputLimits& limits) const;
  Feasibility speed_feasibility(const StateLimits& limits) const;
  bool altitude_feasible(const StateLimits& limits) const;
  bool descent_feasible(const StateLimits& limits) const;
  // All: input and speed feasible, altitude and descent feasible (indeterminable fails).
  bool feasible(const InputLimits& input, const StateLimits& state) const;

  // The position polynomial of axis i (0 x, 1 y, 2 z) [m].
  const Quintic& axis(int i) const { return poly_[static_cast<std::size_t>(i)]; }

 private:
  Feasibility input_section(double t1, double t2, const InputLimits& limits) const;
  Feasibility speed_section(double t1, double t2, double speed_max) const;

  double duration_ = 0, cost_ = 0;
  std::array<Quintic, 3> poly_{};
  // Per axis, the roots in [0, T] of the snap (jerk extremes), the jerk (acceleration extremes)
  // and the acceleration (velocity extremes), computed once.
  struct Roots {
    std::array<double, 4> t{};
    int n = 0;
  };
  std::array<Roots, 3> snap_roots_{}, jerk_roots_{}, accel_roots_{};
};

}  // namespace aerie::landing
