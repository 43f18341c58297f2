#include "agent/control/tracking_controller.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "protocol/constants.hpp"

namespace aerie::control {
namespace {

// exp(M) by scaling and squaring with a Taylor series (M small and dense here).
Eigen::MatrixXd expm(const Eigen::MatrixXd& M) {
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  while (norm / std::pow(2.0, s) > 0.25) ++s;
  const Eigen::MatrixXd A = M / std::pow(2.0, s);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(M.rows(), M.cols());
  Eigen::MatrixXd sum = term;
  for (int k = 1; k <= 20; ++k) {
    term = term * A / k;
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

double kkt_violation(const Eigen::VectorXd& u, const Eigen::VectorXd& grad,
                     const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) {
  double worst = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    double v = 0;
    if (u(i) <= lb(i) && u(i) >= ub(i))
      v = 0;  // fixed variable
    else if (u(i) <= lb(i))
      v = std::max(0.0, -grad(i));
    else if (u(i) >= ub(i))
      v = std::max(0.0, grad(i));
    else
      v = std::abs(grad(i));
    worst = std::max(worst, v);
  }
  return worst;
}

double wrap_pi(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

Eigen::VectorXd solve_box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                             const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                             double tolerance) {
  const Eigen::Index n = g.size();
  Eigen::VectorXd u = H.ldlt().solve(-g).cwiseMax(lb).cwiseMin(ub);
  Eigen::VectorXd grad = H * u + g;
  // Active set: a variable on a bound whose gradient pushes it outwards stays bound; the
  // others are free and solved for; violated ones are clipped and the iteration repeats.
  for (int iter = 0; iter < 3 * n + 10; ++iter) {
    if (kkt_violation(u, grad, lb, ub) <= tolerance) return u;
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < n; ++i) {
      const bool hold = (u(i) <= lb(i) && grad(i) >= 0) || (u(i) >= ub(i) && grad(i) <= 0);
      if (!hold) free.push_back(i);
    }
    if (free.empty()) break;
    const auto m = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd Hff(m, m);
    Eigen::VectorXd rhs(m);
    for (Eigen::Index a = 0; a < m; ++a) {
      rhs(a) = -g(free[a]);
      for (Eigen::Index j = 0; j < n; ++j) rhs(a) -= H(free[a], j) * u(j);
      for (Eigen::Index b = 0; b < m; ++b) {
        Hff(a, b) = H(free[a], free[b]);
        rhs(a) += H(free[a], free[b]) * u(free[b]);
      }
    }
    const Eigen::VectorXd uf = Hff.ldlt().solve(rhs);
    for (Eigen::Index a = 0; a < m; ++a) u(free[a]) = std::clamp(uf(a), lb(free[a]), ub(free[a]));
    grad = H * u + g;
  }
  // Polish: projected coordinate descent converges for any SPD H.
  for (int sweep = 0; sweep < 2000; ++sweep) {
    if (kkt_violation(u, grad, lb, ub) <= tolerance) break;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ui = std::clamp(u(i) - grad(i) / H(i, i), lb(i), ub(i));
      const double delta = ui - u(i);
      if (delta != 0) {
        u(i) = ui;
        grad += H.col(i) * delta;
      }
    }
  }
  return u;
}

AxisMpc::AxisMpc(const Eigen::MatrixXd& Ac, const Eigen::VectorXd& Bc, const Eigen::VectorXd& Ec,
                 const Eigen::VectorXd& q, double r, double step_s, int steps)
    : n_(static_cast<int>(Ac.rows())), steps_(steps), r_(r) {
  if (steps < 1 || !(step_s > 0) || !(r > 0))
    throw std::invalid_argument("AxisMpc: steps >= 1, step > 0 and r > 0 required");
  const int n = n_;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2, n + 2);
  M.topLeftCorner(n, n) = Ac;
  M.block(0, n, n, 1) = Bc;
  M.block(0, n + 1, n, 1) = Ec;
  const Eigen::MatrixXd F = expm(M * step_s);
  A_ = F.topLeftCorner(n, n);
  B_ = F.block(0, n, n, 1);
  E_ = F.block(0, n + 1, n, 1);
  const int N = steps;
  Phi_ = Eigen::MatrixXd::Zero(N * n, n);
  Gamma_ = Eigen::MatrixXd::Zero(N * n, N);
  Psi_ = Eigen::VectorXd::Zero(N * n);
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < N; ++k) {
    psi = A_ * psi + E_;
    Ak = A_ * Ak;
    Phi_.block(k * n, 0, n, n) = Ak;
    Psi_.segment(k * n, n) = psi;
    // x_{k+1} = A x_k + B u_k: input j contributes A^{k-j} B.
    Eigen::VectorXd col = B_;
    for (int j = k; j >= 0; --j) {
      Gamma_.block(k * n, j, n, 1) = col;
      col = A_ * col;
    }
  }
  Qbar_ = q.replicate(N, 1);
  GtQ_ = Gamma_.transpose() * Qbar_.asDiagonal();
  H_ = GtQ_ * Gamma_ + r * Eigen::MatrixXd::Identity(N, N);
}

Eigen::VectorXd AxisMpc::solve(const Eigen::VectorXd& x0, double d, const Eigen::MatrixXd& x_ref,
                               const Eigen::VectorXd& u_ref, double lb, double ub) const {
  Eigen::VectorXd xr(steps_ * n_);
  for (int k = 0; k < steps_; ++k) xr.segment(k * n_, n_) = x_ref.row(k).transpose();
  const Eigen::VectorXd free = Phi_ * x0 + Psi_ * d - xr;
  const Eigen::VectorXd g = GtQ_ * free - r_ * u_ref;
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(steps_, std::min(lb, ub));
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(steps_, ub);
  return solve_box_qp(H_, g, lo, hi, 1e-8);
}

namespace {

AxisMpc horizontal(const ControllerConfig& c, double tau) {
  Eigen::Matrix3d A;
  A << 0, 1, 0, 0, -c.drag, 1, 0, 0, -1 / tau;
  const Eigen::Vector3d B(0, 0, 1 / tau), E(0, 1, 0);
  const Eigen::Vector3d q(c.q_position, c.q_velocity, c.q_acceleration);
  const int N = static_cast<int>(std::lround(c.horizon_s / c.horizon_step_s));
  return AxisMpc(A, B, E, q, c.r_input, c.horizon_step_s, N);
}

AxisMpc vertical(const ControllerConfig& c) {
  Eigen::Matrix2d A;
  A << 0, 1, 0, -c.drag;
  const Eigen::Vector2d B(0, 1), E(0, 1);
  const Eigen::Vector2d q(c.q_position_z, c.q_velocity_z);
  const int N = static_cast<int>(std::lround(c.horizon_s / c.horizon_step_s));
  return AxisMpc(A, B, E, q, c.r_input_z, c.horizon_step_s, N);
}

}  // namespace

TrackingController::TrackingController(ControllerConfig config)
    : cfg_(config),
      x_(horizontal(cfg_, cfg_.pitch_time_constant)),
      y_(horizontal(cfg_, cfg_.roll_time_constant)),
      z_(vertical(cfg_)),
      steps_(x_.steps()) {
  reset();
}

void TrackingController::reset() {
  initialized_ = false;
  v_hat_.setZero();
  d_hat_.setZero();
  last_thrust_ = kG;
  last_fz_ = kG;
}

hal::AttitudeThrustCommand TrackingController::update(
    const estimation::Estimate& est, std::span<const navigation::Setpoint> reference, double dt) {
  if (reference.empty()) throw std::invalid_argument("TrackingController: empty reference");
  const Eigen::Matrix3d R = est.orientation.toRotationMatrix();
  const Eigen::Vector3d zb = R.col(2);
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Vector3d& v = est.velocity;

  // Disturbance observer on the velocity, driven by the model with the last command.
  if (!initialized_) {
    v_hat_ = v;
    d_hat_.setZero();
    initialized_ = true;
  } else if (dt > 0) {
    const Eigen::Vector3d a_model = last_thrust_ * zb - Eigen::Vector3d(0, 0, kG) - cfg_.drag * v;
    const Eigen::Vector3d e = v - v_hat_;
    const double w = cfg_.observer_bandwidth;
    v_hat_ += (a_model + d_hat_ + 2 * w * e) * dt;
    d_hat_ += w * w * e * dt;
    d_hat_ = d_hat_.cwiseMax(-cfg_.disturbance_limit).cwiseMin(cfg_.disturbance_limit);
  }

  const int N = steps_;
  auto sp = [&](int k) -> const navigation::Setpoint& {
    return reference[static_cast<std::size_t>(
        std::min<std::size_t>(static_cast<std::size_t>(k), reference.size() - 1))];
  };
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto to_h = [c, s](const Eigen::Vector3d& w) {
    return Eigen::Vector2d(c * w.x() + s * w.y(), -s * w.x() + c * w.y());
  };

  // Vertical.
  const double tilt_x = cfg_.pitch_gain * cfg_.tilt_limit_rad;  // achievable angles
  const double tilt_y = cfg_.roll_gain * cfg_.tilt_limit_rad;
  double fz = 0;
  {
    Eigen::MatrixXd xr(N, 2);
    Eigen::VectorXd ur(N);
    for (int k = 0; k < N; ++k) {
      const navigation::Setpoint& a = sp(k + 1);
      xr.row(k) << a.position.z(), a.velocity.z();
      const navigation::Setpoint& b = sp(k);
      ur(k) = b.acceleration.z() + cfg_.drag * b.velocity.z() - d_hat_.z();
    }
    const double lb = cfg_.thrust_min - kG + cfg_.thrust_floor_margin;
    const double ub = cfg_.thrust_max * std::cos(std::max(tilt_x, tilt_y)) - kG;
    const Eigen::Vector2d x0(est.position.z(), v.z());
    fz = kG + z_.solve(x0, d_hat_.z(), xr, ur, lb, ub)(0);
  }

  // Horizontal, in the heading frame.
  const Eigen::Vector2d a_now = to_h(last_fz_ * zb / std::max(zb.z(), 0.5));
  const Eigen::Vector2d p_h = to_h(est.position), v_h = to_h(v), d_h = to_h(d_hat_);
  Eigen::Vector2d u;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::MatrixXd xr(N, 3);
    Eigen::VectorXd ur(N);
    for (int k = 0; k < N; ++k) {
      const navigation::Setpoint& a = sp(k + 1);
      const Eigen::Vector2d pa = to_h(a.position), va = to_h(a.velocity);
      const double ua = to_h(a.acceleration)(axis) + cfg_.drag * va(axis) - d_h(axis);
      xr.row(k) << pa(axis), va(axis), ua;
      const navigation::Setpoint& b = sp(k);
      ur(k) = to_h(b.acceleration)(axis) + cfg_.drag * to_h(b.velocity)(axis) - d_h(axis);
    }
    const double amax =
        cfg_.input_margin * std::max(fz, 0.5 * kG) * std::tan(axis == 0 ? tilt_x : tilt_y);
    const Eigen::Vector3d x0(p_h(axis), v_h(axis), a_now(axis));
    const AxisMpc& mpc = axis == 0 ? x_ : y_;
    u(axis) = mpc.solve(x0, d_h(axis), xr, ur, -amax, amax)(0);
  }

  // Attitude and thrust producing (u, fz) in the heading frame.
  double pitch = std::atan2(u.x(), fz);
  double roll = std::atan2(-u.y(), std::hypot(u.x(), fz));
  pitch = std::clamp(pitch, -tilt_x, tilt_x);
  roll = std::clamp(roll, -tilt_y, tilt_y);
  const double thrust =
      std::clamp(fz / (std::cos(roll) * std::cos(pitch)), cfg_.thrust_min, cfg_.thrust_max);
  hal::AttitudeThrustCommand cmd;
  cmd.pitch_rad = pitch / cfg_.pitch_gain;
  cmd.roll_rad = roll / cfg_.roll_gain;
  cmd.yaw_rad = wrap_pi(reference[0].yaw + est.odom_yaw);
  cmd.thrust_mps2 = thrust;
  last_thrust_ = thrust;
  last_fz_ = thrust * std::cos(roll) * std::cos(pitch);
  return cmd;
}

}  // namespace aerie::control
