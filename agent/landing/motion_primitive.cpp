#include "agent/landing/motion_primitive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerie::landing {
namespace {

constexpr double kGravity = 9.81;          // [m/s^2]
constexpr double kSpeedMinSection = 0.02;  // [s] the speed test's recursion floor

double horner(const double* c, int degree, double t) {
  double r = c[degree];
  for (int k = degree - 1; k >= 0; --k) r = r * t + c[k];
  return r;
}

// Coefficients of the n-th derivative of a quintic, ascending, degree 5 - n.
std::array<double, 6> derivative(const Quintic& p, int n) {
  std::array<double, 6> d{};
  for (int k = n; k <= 5; ++k) {
    double f = 1;
    for (int m = 0; m < n; ++m) f *= k - m;
    d[static_cast<std::size_t>(k - n)] = f * p[static_cast<std::size_t>(k)];
  }
  return d;
}

struct Range {
  double lo, hi;
};

// Extremes over [t1, t2] of the polynomial c (degree `degree`), given the roots of its
// derivative on the whole primitive.
template <class RootsT>
Range extremes(const double* c, int degree, double t1, double t2, const RootsT& critical) {
  double lo = horner(c, degree, t1), hi = lo;
  const double e = horner(c, degree, t2);
  lo = std::min(lo, e);
  hi = std::max(hi, e);
  for (int k = 0; k < critical.n; ++k) {
    const double t = critical.t[static_cast<std::size_t>(k)];
    if (t <= t1 || t >= t2) continue;
    const double v = horner(c, degree, t);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo, hi};
}

double max_square(const Range& r) { return std::max(r.lo * r.lo, r.hi * r.hi); }
double min_square(const Range& r) {
  return r.lo <= 0 && r.hi >= 0 ? 0.0 : std::min(r.lo * r.lo, r.hi * r.hi);
}

Feasibility combine(Feasibility a, Feasibility b) {
  if (a == Feasibility::kInfeasible || b == Feasibility::kInfeasible)
    return Feasibility::kInfeasible;
  if (a == Feasibility::kIndeterminable || b == Feasibility::kIndeterminable)
    return Feasibility::kIndeterminable;
  return Feasibility::kFeasible;
}

}  // namespace

int roots_in(const double* c, int degree, double lo, double hi, double* out) {
  while (degree > 0 && c[degree] == 0) --degree;
  if (degree <= 0 || !(hi >= lo)) return 0;
  if (degree == 1) {
    const double t = -c[0] / c[1];
    if (t < lo || t > hi) return 0;
    out[0] = t;
    return 1;
  }
  double d[5];
  for (int k = 1; k <= degree; ++k) d[k - 1] = k * c[k];
  double breaks[7];
  int nb = 0;
  breaks[nb++] = lo;
  double critical[5];
  const int nc = roots_in(d, degree - 1, lo, hi, critical);
  for (int k = 0; k < nc; ++k) breaks[nb++] = critical[k];
  breaks[nb++] = hi;
  int n = 0;
  for (int k = 0; k + 1 < nb; ++k) {
    double a = breaks[k], b = breaks[k + 1];
    double fa = horner(c, degree, a);
    const double fb = horner(c, degree, b);
    if (fa == 0) {
      if (n == 0 || out[n - 1] != a) out[n++] = a;
      continue;
    }
    if (fb == 0) {
      out[n++] = b;
      continue;
    }
    if ((fa < 0) == (fb < 0)) continue;
    const double tol = 1e-12 * std::max(1.0, hi - lo);
    while (b - a > tol) {
      const double m = 0.5 * (a + b);
      const double fm = horner(c, degree, m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    out[n++] = 0.5 * (a + b);
  }
  return n;
}

MotionPrimitive::MotionPrimitive(const KinematicState& start, const KinematicState& end,
                                 double duration_s)
    : duration_(duration_s) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw std::invalid_argument("motion primitive: duration must be positive and finite");
  if (!start.position.allFinite() || !start.velocity.allFinite() ||
      !start.acceleration.allFinite() || !end.position.allFinite() || !end.velocity.allFinite() ||
      !end.acceleration.allFinite())
    throw std::invalid_argument("motion primitive: states must be finite");
  const double T = duration_s, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  cost_ = 0;
  for (int i = 0; i < 3; ++i) {
    const double p0 = start.position[i], v0 = start.velocity[i], a0 = start.acceleration[i];
    const double dp = end.position[i] - p0 - v0 * T - 0.5 * a0 * T2;
    const double dv = end.velocity[i] - v0 - a0 * T;
    const double da = end.acceleration[i] - a0;
    const double alpha = (720 * dp - 360 * T * dv + 60 * T2 * da) / T5;
    const double beta = (-360 * T * dp + 168 * T2 * dv - 24 * T3 * da) / T5;
    const double gamma = (60 * T2 * dp - 24 * T3 * dv + 3 * T4 * da) / T5;
    cost_ += gamma * gamma + beta * gamma * T + beta * beta * T2 / 3 + alpha * gamma * T2 / 3 +
             alpha * beta * T3 / 4 + alpha * alpha * T4 / 20;
    Quintic& q = poly_[static_cast<std::size_t>(i)];
    q = {p0, v0, a0 / 2, gamma / 6, beta / 24, alpha / 120};
    const auto snap = derivative(q, 4), jerk = derivative(q, 3), accel = derivative(q, 2);
    Roots& s = snap_roots_[static_cast<std::size_t>(i)];
    s.n = roots_in(snap.data(), 1, 0, T, s.t.data());
    Roots& j = jerk_roots_[static_cast<std::size_t>(i)];
    j.n = roots_in(jerk.data(), 2, 0, T, j.t.data());
    Roots& a = accel_roots_[static_cast<std::size_t>(i)];
    a.n = roots_in(accel.data(), 3, 0, T, a.t.data());
  }
}

Eigen::Vector3d MotionPrimitive::position(double t) const {
  t = std::clamp(t, 0.0, duration_);
  return {horner(poly_[0].data(), 5, t), horner(poly_[1].data(), 5, t),
          horner(poly_[2].data(), 5, t)};
}

Eigen::Vector3d MotionPrimitive::velocity(double t) const {
  t = std::clamp(t, 0.0, duration_);
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i)
    r[i] = horner(derivative(poly_[static_cast<std::size_t>(i)], 1).data(), 4, t);
  return r;
}

Eigen::Vector3d MotionPrimitive::acceleration(double t) const {
  t = std::clamp(t, 0.0, duration_);
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i)
    r[i] = horner(derivative(poly_[static_cast<std::size_t>(i)], 2).data(), 3, t);
  return r;
}

Eigen::Vector3d MotionPrimitive::jerk(double t) const {
  t = std::clamp(t, 0.0, duration_);
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i)
    r[i] = horner(derivative(poly_[static_cast<std::size_t>(i)], 3).data(), 2, t);
  return r;
}

KinematicState MotionPrimitive::state(double t) const {
  return {position(t), velocity(t), acceleration(t)};
}

Feasibility MotionPrimitive::input_section(double t1, double t2, const InputLimits& l) const {
  std::array<Range, 3> acc, jer;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto a = derivative(poly_[i], 2), j = derivative(poly_[i], 3);
    acc[i] = extremes(a.data(), 3, t1, t2, jerk_roots_[i]);
    jer[i] = extremes(j.data(), 2, t1, t2, snap_roots_[i]);
  }
  acc[2].lo += kGravity;
  acc[2].hi += kGravity;
  // The thrust vector at the section's start, exactly: a violation there is a violation.
  const Eigen::Vector3d f1 = acceleration(t1) + Eigen::Vector3d(0, 0, kGravity);
  const double f1n = f1.norm();
  if (f1n < l.thrust_min_mps2 || f1n > l.thrust_max_mps2) return Feasibility::kInfeasible;
  if (std::atan2(f1.head<2>().norm(), f1.z()) > l.tilt_max_rad) return Feasibility::kInfeasible;
  const double fmax = std::sqrt(max_square(acc[0]) + max_square(acc[1]) + max_square(acc[2]));
  const double fmin = std::sqrt(min_square(acc[0]) + min_square(acc[1]) + min_square(acc[2]));
  if (fmax < l.thrust_min_mps2 || fmin > l.thrust_max_mps2) return Feasibility::kInfeasible;
  const double horizontal = std::sqrt(max_square(acc[0]) + max_square(acc[1]));
  const double jmax = std::sqrt(max_square(jer[0]) + max_square(jer[1]) + max_square(jer[2]));
  const bool tilt_ok = acc[2].lo > 0 && horizontal <= std::tan(l.tilt_max_rad) * acc[2].lo;
  if (fmin >= l.thrust_min_mps2 && fmax <= l.thrust_max_mps2 && tilt_ok && fmin > 0 &&
      jmax <= l.body_rate_max_rps * fmin)
    return Feasibility::kFeasible;
  if (t2 - t1 < l.min_section_s) return Feasibility::kIndeterminable;
  const double m = 0.5 * (t1 + t2);
  const Feasibility first = input_section(t1, m, l);
  if (first == Feasibility::kInfeasible) return first;
  return combine(first, input_section(m, t2, l));
}

Feasibility MotionPrimitive::input_feasibility(const InputLimits& limits) const {
  const Eigen::Vector3d f = acceleration(duration_) + Eigen::Vector3d(0, 0, kGravity);
  if (f.norm() < limits.thrust_min_mps2 || f.norm() > limits.thrust_max_mps2 ||
      std::atan2(f.head<2>().norm(), f.z()) > limits.tilt_max_rad)
    return Feasibility::kInfeasible;
  return input_section(0, duration_, limits);
}

Feasibility MotionPrimitive::speed_section(double t1, double t2, double speed_max) const {
  double bound2 = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = derivative(poly_[i], 1);
    bound2 += max_square(extremes(v.data(), 4, t1, t2, accel_roots_[i]));
  }
  if (bound2 <= speed_max * speed_max) return Feasibility::kFeasible;
  if (velocity(t1).norm() > speed_max || velocity(t2).norm() > speed_max)
    return Feasibility::kInfeasible;
  if (t2 - t1 < kSpeedMinSection) return Feasibility::kIndeterminable;
  const double m = 0.5 * (t1 + t2);
  const Feasibility first = speed_section(t1, m, speed_max);
  if (first == Feasibility::kInfeasible) return first;
  return combine(first, speed_section(m, t2, speed_max));
}

Feasibility MotionPrimitive::speed_feasibility(const StateLimits& limits) const {
  return speed_section(0, duration_, limits.speed_max_mps);
}

bool MotionPrimitive::altitude_feasible(const StateLimits& limits) const {
  const auto vz = derivative(poly_[2], 1);
  double roots[4];
  const int n = roots_in(vz.data(), 4, 0, duration_, roots);
  double lowest = std::min(horner(poly_[2].data(), 5, 0), horner(poly_[2].data(), 5, duration_));
  for (int k = 0; k < n; ++k) lowest = std::min(lowest, horner(poly_[2].data(), 5, roots[k]));
  return lowest >= limits.altitude_min_m;
}

bool MotionPrimitive::descent_feasible(const StateLimits& limits) const {
  if (!std::isfinite(limits.descent_max_mps)) return true;
  const auto vz = derivative(poly_[2], 1);
  return extremes(vz.data(), 4, 0, duration_, accel_roots_[2]).lo >= -limits.descent_max_mps;
}

bool MotionPrimitive::feasible(const InputLimits& input, const StateLimits& state) const {
  return altitude_feasible(state) && descent_feasible(state) &&
         speed_feasibility(state) == Feasibility::kFeasible &&
         input_feasibility(input) == Feasibility::kFeasible;
}

}  // namespace aerie::landing
