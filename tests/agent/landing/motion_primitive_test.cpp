// The closed-form minimum-jerk primitive: boundary states, the cost against numerical
// integration and the rest-to-rest closed form, and the recursive feasibility tests against a
// dense sampling of the same primitives (a test that says feasible must be right at every sample,
// one that says infeasible must be violated somewhere).
#include "agent/landing/motion_primitive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aerie::landing {
namespace {

constexpr double kG = 9.81;

KinematicState random_state(std::mt19937_64& rng, double p, double v, double a) {
  std::uniform_real_distribution<double> u(-1, 1);
  KinematicState s;
  for (int i = 0; i < 3; ++i) {
    s.position[i] = p * u(rng);
    s.velocity[i] = v * u(rng);
    s.acceleration[i] = a * u(rng);
  }
  s.position.z() += 2 * p;
  return s;
}

struct Sampled {
  bool input_ok = true, speed_ok = true;
  double lowest = 1e9;
};

Sampled sample(const MotionPrimitive& m, const InputLimits& l, const StateLimits& s) {
  Sampled r;
  const int n = 4000;
  for (int k = 0; k <= n; ++k) {
    const double t = m.duration() * k / n;
    const Eigen::Vector3d f = m.acceleration(t) + Eigen::Vector3d(0, 0, kG);
    const double rate = m.jerk(t).norm() / f.norm();
    if (f.norm() < l.thrust_min_mps2 || f.norm() > l.thrust_max_mps2 ||
        std::atan2(f.head<2>().norm(), f.z()) > l.tilt_max_rad || rate > l.body_rate_max_rps)
      r.input_ok = false;
    if (m.velocity(t).norm() > s.speed_max_mps) r.speed_ok = false;
    r.lowest = std::min(r.lowest, m.position(t).z());
  }
  return r;
}

TEST(MotionPrimitive, MeetsBothEndStates) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 50; ++i) {
    const KinematicState a = random_state(rng, 10, 3, 2), b = random_state(rng, 10, 3, 2);
    const double T = 0.5 + i * 0.1;
    const MotionPrimitive m(a, b, T);
    EXPECT_LT((m.position(0) - a.position).norm(), 1e-9);
    EXPECT_LT((m.velocity(0) - a.velocity).norm(), 1e-9);
    EXPECT_LT((m.acceleration(0) - a.acceleration).norm(), 1e-9);
    EXPECT_LT((m.position(T) - b.position).norm(), 1e-7);
    EXPECT_LT((m.velocity(T) - b.velocity).norm(), 1e-7);
    EXPECT_LT((m.acceleration(T) - b.acceleration).norm(), 1e-7);
  }
}

TEST(MotionPrimitive, CostIsTheMeanSquaredJerk) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 20; ++i) {
    const KinematicState a = random_state(rng, 5, 2, 1), b = random_state(rng, 5, 2, 1);
    const MotionPrimitive m(a, b, 1.5 + 0.2 * i);
    const int n = 20000;
    double integral = 0;
    for (int k = 0; k < n; ++k) {
      const double t = m.duration() * (k + 0.5) / n;
      integral += m.jerk(t).squaredNorm() * m.duration() / n;
    }
    EXPECT_NEAR(m.cost(), integral / m.duration(), 1e-6 * std::max(1.0, m.cost()));
  }
  // Rest to rest over d in T: the jerk integral is 720 d^2 / T^5.
  KinematicState from, to;
  to.position = {3, 0, 0};
  const MotionPrimitive rest(from, to, 2);
  EXPECT_NEAR(rest.cost() * 2, 720 * 9 / 32.0, 1e-9);
}

TEST(MotionPrimitive, IsTheMinimumOverPerturbedTrajectories) {
  KinematicState a, b;
  a.velocity = {1, 0, 0};
  b.position = {4, 2, 1};
  const double T = 2;
  const MotionPrimitive m(a, b, T);
  // x(t) + eps t^3 (T - t)^3 keeps the end states and raises the jerk integral.
  for (double eps : {-0.01, 0.005, 0.02}) {
    const int n = 20000;
    double integral = 0;
    for (int k = 0; k < n; ++k) {
      const double t = T * (k + 0.5) / n, u = T - t;
      // third derivative of t^3 u^3 = 6 u^3 - 54 t u^2 + 54 t^2 u - 6 t^3
      const double extra = eps * (6 * u * u * u - 54 * t * u * u + 54 * t * t * u - 6 * t * t * t);
      Eigen::Vector3d j = m.jerk(t);
      j.x() += extra;
      integral += j.squaredNorm() * T / n;
    }
    EXPECT_GT(integral / T, m.cost());
  }
}

TEST(MotionPrimitive, RootsInAnInterval) {
  // (t - 0.3)(t - 0.7)(t - 1.5) = t^3 - 2.5 t^2 + 1.71 t - 0.315
  const double c[4] = {-0.315, 1.71, -2.5, 1};
  double r[3];
  ASSERT_EQ(roots_in(c, 3, 0, 1, r), 2);
  EXPECT_NEAR(r[0], 0.3, 1e-9);
  EXPECT_NEAR(r[1], 0.7, 1e-9);
  ASSERT_EQ(roots_in(c, 3, -5, 5, r), 3);
  EXPECT_NEAR(r[2], 1.5, 1e-9);
  const double none[3] = {1, 0, 1};  // t^2 + 1
  EXPECT_EQ(roots_in(none, 2, -3, 3, r), 0);
}

TEST(MotionPrimitive, FeasibilityAgreesWithDenseSampling) {
  std::mt19937_64 rng(3);
  InputLimits l;
  StateLimits s;
  s.speed_max_mps = 6;
  s.altitude_min_m = 0.5;
  int feasible = 0, infeasible = 0;
  for (int i = 0; i < 400; ++i) {
    const KinematicState a = random_state(rng, 6, 4, 2), b = random_state(rng, 6, 4, 2);
    std::uniform_real_distribution<double> T(0.8, 6);
    const MotionPrimitive m(a, b, T(rng));
    const Sampled truth = sample(m, l, s);
    const Feasibility in = m.input_feasibility(l);
    if (in == Feasibility::kFeasible) {
      EXPECT_TRUE(truth.input_ok) << i;
      ++feasible;
    }
    if (in == Feasibility::kInfeasible) {
      EXPECT_FALSE(truth.input_ok) << i;
      ++infeasible;
    }
    const Feasibility sp = m.speed_feasibility(s);
    if (sp == Feasibility::kFeasible) {
      EXPECT_TRUE(truth.speed_ok) << i;
    }
    if (sp == Feasibility::kInfeasible) {
      EXPECT_FALSE(truth.speed_ok) << i;
    }
    EXPECT_EQ(m.altitude_feasible(s), truth.lowest >= s.altitude_min_m - 1e-9) << i;
  }
  // Both answers occur (the draw covers gentle and violent primitives).
  EXPECT_GT(feasible, 40);
  EXPECT_GT(infeasible, 40);
}

TEST(MotionPrimitive, HoverIsFeasibleAndAFreeFallIsNot) {
  KinematicState a, b;
  a.position = b.position = {0, 0, 5};
  EXPECT_TRUE(MotionPrimitive(a, b, 1).feasible({}, {}));
  b.position = {0, 0, -5};  // 10 m down in 1 s needs far more than 1 g downwards
  EXPECT_EQ(MotionPrimitive(a, b, 1).input_feasibility({}), Feasibility::kInfeasible);
  b.position = {30, 0, 5};  // 30 m sideways in 2 s: too much tilt
  EXPECT_EQ(MotionPrimitive(a, b, 2).input_feasibility({}), Feasibility::kInfeasible);
}

TEST(MotionPrimitive, RefusesBadInput) {
  KinematicState a, b;
  EXPECT_THROW(MotionPrimitive(a, b, 0), std::invalid_argument);
  EXPECT_THROW(MotionPrimitive(a, b, -1), std::invalid_argument);
  EXPECT_THROW(MotionPrimitive(a, b, std::nan("")), std::invalid_argument);
  b.velocity.x() = std::nan("");
  EXPECT_THROW(MotionPrimitive(a, b, 1), std::invalid_argument);
}

}  // namespace
}  // namespace aerie::landing
