#include "agent/estimation/eskf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "protocol/constants.hpp"

namespace aerie::estimation {
namespace {

// Error-state blocks.
constexpr int P_ = 0, V_ = 3, TH = 6, BA = 9, BG = 12, T_ = 15, PSI = 18;

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Quaterniond exp_q(const Eigen::Vector3d& th) {
  const double a = th.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1, th.x() / 2, th.y() / 2, th.z() / 2).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, th / a));
}

Eigen::Vector3d log_q(const Eigen::Quaterniond& q) {
  Eigen::AngleAxisd aa(q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q);
  double a = aa.angle();
  if (a > M_PI) a -= 2 * M_PI;
  return aa.axis() * a;
}

Eigen::Matrix3d rz(double psi) { return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).matrix(); }

std::string fmt(const char* f, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

Eskf::Eskf(EskfConfig config) : cfg_(std::move(config)) {}

const ErrorCov& Eskf::covariance() const { return buffer_.back().P; }

Estimate Eskf::estimate() const {
  const Entry& e = buffer_.back();
  Estimate out;
  out.stamp = e.stamp;
  out.position = e.x.p;
  out.velocity = e.x.v;
  out.orientation = e.x.q;
  out.accel_bias = e.x.ba;
  out.gyro_bias = e.x.bg;
  out.odom_offset = e.x.t;
  out.odom_yaw = e.x.psi;
  out.position_cov = e.P.block<3, 3>(P_, P_);
  return out;
}

void Eskf::propagate(const Nominal& x0, const ErrorCov& P0, const hal::ImuSample& u, double dt,
                     Nominal& x, ErrorCov& P) const {
  const Eigen::Matrix3d R = x0.q.toRotationMatrix();
  const Eigen::Vector3d f = u.accel - x0.ba, w = u.gyro - x0.bg;
  const Eigen::Vector3d a = R * f + Eigen::Vector3d(0, 0, -kG);
  x = x0;
  x.p = x0.p + x0.v * dt + 0.5 * a * dt * dt;
  x.v = x0.v + a * dt;
  x.q = (x0.q * exp_q(w * dt)).normalized();

  ErrorCov F = ErrorCov::Identity();
  F.block<3, 3>(P_, V_) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(V_, TH) = -R * skew(f) * dt;
  F.block<3, 3>(V_, BA) = -R * dt;
  F.block<3, 3>(TH, TH) = exp_q(w * dt).toRotationMatrix().transpose();
  F.block<3, 3>(TH, BG) = -Eigen::Matrix3d::Identity() * dt;

  Eigen::Matrix<double, kErrorDim, 1> q = Eigen::Matrix<double, kErrorDim, 1>::Zero();
  const double an = cfg_.accel_noise_std * dt, gn = cfg_.gyro_noise_std * dt;
  q.segment<3>(V_).setConstant(an * an);
  q.segment<3>(TH).setConstant(gn * gn);
  q.segment<3>(BA).setConstant(cfg_.accel_bias_walk * cfg_.accel_bias_walk * dt);
  q.segment<3>(BG).setConstant(cfg_.gyro_bias_walk * cfg_.gyro_bias_walk * dt);
  q.segment<3>(T_).setConstant(cfg_.odom_position_walk * cfg_.odom_position_walk * dt);
  q(PSI) = cfg_.odom_yaw_walk * cfg_.odom_yaw_walk * dt;
  P = F * P0 * F.transpose();
  P.diagonal() += q;
  P = 0.5 * (P + P.transpose()).eval();
}

std::optional<Estimate> Eskf::add_imu(const hal::ImuSample& s) {
  ++stats_.imu;
  if (buffer_.empty()) {
    last_imu_ = s;
    return std::nullopt;
  }
  const Entry& last = buffer_.back();
  const double dt = to_seconds(s.stamp - last.stamp);
  if (dt <= 0) return std::nullopt;  // out of order or duplicate: ignored
  Entry e;
  e.stamp = s.stamp;
  e.imu = s;
  propagate(last.x, last.P, s, std::min(dt, 0.05), e.x, e.P);
  buffer_.push_back(std::move(e));
  while (buffer_.size() > 2 && to_seconds(s.stamp - buffer_.front().stamp) > cfg_.buffer_s)
    buffer_.pop_front();
  last_imu_ = s;
  return estimate();
}

void Eskf::initialize(const hal::VioOdometry& o) {
  Entry e;
  e.stamp = std::max(o.stamp, last_imu_->stamp);
  e.imu = *last_imu_;
  // psi = 0: the odom heading starts on enu's (see the header).
  e.x.q = o.orientation.normalized();
  e.x.p = o.position;
  e.x.v = o.velocity;
  e.x.t = Eigen::Vector3d::Zero();
  e.x.psi = 0;
  e.P.setZero();
  auto sq = [](double v) { return v * v; };
  e.P.diagonal().segment<3>(P_).setConstant(sq(cfg_.initial_position_std));
  e.P.diagonal().segment<3>(V_).setConstant(sq(cfg_.initial_velocity_std));
  e.P.diagonal().segment<3>(TH).setConstant(sq(cfg_.initial_tilt_std));
  e.P.diagonal().segment<3>(BA).setConstant(sq(cfg_.initial_accel_bias_std));
  e.P.diagonal().segment<3>(BG).setConstant(sq(cfg_.initial_gyro_bias_std));
  // t = odom - Rz(psi) p: as uncertain as p and fully correlated with it.
  e.P.block<3, 3>(T_, T_) = e.P.block<3, 3>(P_, P_);
  e.P.block<3, 3>(T_, P_) = -e.P.block<3, 3>(P_, P_);
  e.P.block<3, 3>(P_, T_) = -e.P.block<3, 3>(P_, P_);
  e.P(PSI, PSI) = sq(cfg_.initial_odom_yaw_std);
  buffer_.push_back(std::move(e));
}

std::optional<std::size_t> Eskf::slot(Time stamp) {
  if (stamp >= buffer_.back().stamp) return buffer_.size() - 1;
  if (stamp < buffer_.front().stamp) {
    ++stats_.too_old;
    return std::nullopt;
  }
  ++stats_.delayed;
  // Last entry at or before the stamp.
  auto it = std::upper_bound(buffer_.begin(), buffer_.end(), stamp,
                             [](Time t, const Entry& e) { return t < e.stamp; });
  return static_cast<std::size_t>(std::distance(buffer_.begin(), it) - 1);
}

template <int M>
bool Eskf::update(std::size_t i, const Eigen::Matrix<double, M, 1>& r,
                  const Eigen::Matrix<double, M, kErrorDim>& H, Eigen::Matrix<double, M, M> R,
                  double gate, bool force) {
  Entry& e = buffer_[i];
  Eigen::Matrix<double, M, M> S = H * e.P * H.transpose() + R;
  double d2 = r.dot(S.ldlt().solve(r));
  if (d2 > gate) {
    if (!force) return false;
    for (int k = 0; k < 4 && d2 > gate; ++k) {
      R *= d2 / gate;
      S = H * e.P * H.transpose() + R;
      d2 = r.dot(S.ldlt().solve(r));
    }
  }
  const Eigen::Matrix<double, kErrorDim, M> K = e.P * H.transpose() * S.inverse();
  const Eigen::Matrix<double, kErrorDim, 1> dx = K * r;
  const ErrorCov IKH = ErrorCov::Identity() - K * H;
  e.P = IKH * e.P * IKH.transpose() + K * R * K.transpose();
  e.P = 0.5 * (e.P + e.P.transpose()).eval();
  e.x.p += dx.template segment<3>(P_);
  e.x.v += dx.template segment<3>(V_);
  e.x.q = (e.x.q * exp_q(dx.template segment<3>(TH))).normalized();
  e.x.ba += dx.template segment<3>(BA);
  e.x.bg += dx.template segment<3>(BG);
  e.x.t += dx.template segment<3>(T_);
  e.x.psi += dx(PSI);
  return true;
}

void Eskf::repropagate(std::size_t from) {
  for (std::size_t k = from; k < buffer_.size(); ++k) {
    const Entry& prev = buffer_[k - 1];
    Entry& e = buffer_[k];
    const double dt = std::min(to_seconds(e.stamp - prev.stamp), 0.05);
    propagate(prev.x, prev.P, e.imu, dt, e.x, e.P);
    // Accepted once, so re-applied (onto the gate if need be), never dropped.
    for (const hal::VioOdometry& o : e.vio) apply_vio(k, o, true);
    for (RtkMeasurement m : e.rtk) {
      m.force = true;
      apply_rtk(k, m);
    }
  }
}

void Eskf::add_vio(const hal::VioOdometry& o) {
  if (buffer_.empty()) {
    if (last_imu_) initialize(o);
    return;
  }
  const auto i = slot(o.stamp);
  if (!i) return;
  const bool force = vio_rejections_in_a_row_ >= cfg_.force_after_rejections;
  if (apply_vio(*i, o, force)) {
    ++stats_.vio_fused;
    vio_rejections_in_a_row_ = 0;
    buffer_[*i].vio.push_back(o);
    repropagate(*i + 1);
  } else {
    ++stats_.vio_rejected;
    ++vio_rejections_in_a_row_;
  }
}

bool Eskf::apply_vio(std::size_t i, const hal::VioOdometry& o, bool force) {
  const Entry& e = buffer_[i];
  const double dt = std::clamp(to_seconds(o.stamp - e.stamp), 0.0, 0.05);
  const Eigen::Matrix3d Rz = rz(e.x.psi), Rb = e.x.q.toRotationMatrix();
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d p = e.x.p + e.x.v * dt;

  Eigen::Matrix<double, 9, 1> r;
  Eigen::Matrix<double, 9, kErrorDim> H = Eigen::Matrix<double, 9, kErrorDim>::Zero();
  // Position: odom = Rz(psi) p + t.
  r.segment<3>(0) = o.position - (Rz * p + e.x.t);
  H.block<3, 3>(0, P_) = Rz;
  H.block<3, 3>(0, V_) = Rz * dt;
  H.block<3, 3>(0, T_) = Eigen::Matrix3d::Identity();
  H.block<3, 1>(0, PSI) = ez.cross(Rz * p);
  // Velocity: Rz(psi) v.
  r.segment<3>(3) = o.velocity - Rz * e.x.v;
  H.block<3, 3>(3, V_) = Rz;
  H.block<3, 1>(3, PSI) = ez.cross(Rz * e.x.v);
  // Attitude: odom <- body = Rz(psi) q; residual in body.
  const Eigen::Quaterniond pred(Eigen::AngleAxisd(e.x.psi, ez) * e.x.q);
  r.segment<3>(6) = log_q(pred.conjugate() * o.orientation.normalized());
  H.block<3, 3>(6, TH) = Eigen::Matrix3d::Identity();
  H.block<3, 1>(6, PSI) = Rb.transpose() * ez;

  Eigen::Matrix<double, 9, 9> R = Eigen::Matrix<double, 9, 9>::Zero();
  R.block<3, 3>(0, 0) = o.pose_covariance.block<3, 3>(0, 0);
  R.block<3, 3>(0, 6) = o.pose_covariance.block<3, 3>(0, 3);
  R.block<3, 3>(6, 0) = o.pose_covariance.block<3, 3>(3, 0);
  R.block<3, 3>(6, 6) = o.pose_covariance.block<3, 3>(3, 3);
  R.block<3, 3>(3, 3) = o.velocity_covariance;
  for (int k = 0; k < 3; ++k) {
    R(k, k) = std::max(R(k, k), cfg_.vio_position_var_min);
    R(3 + k, 3 + k) = std::max(R(3 + k, 3 + k), cfg_.vio_velocity_var_min);
    R(6 + k, 6 + k) = std::max(R(6 + k, 6 + k), cfg_.vio_rotation_var_min);
  }
  return update<9>(i, r, H, R, cfg_.gate_vio, force);
}

void Eskf::add_rtk(Time stamp, const Eigen::Vector3d& enu, hal::FixType fix) {
  if (fix == hal::FixType::kFixed && last_fix_ != hal::FixType::kFixed) fixed_since_ = stamp;
  last_fix_ = fix;
  last_fix_stamp_ = stamp;
  if (fix != hal::FixType::kFixed) fixed_fused_in_a_row_ = 0;
  if (fix == hal::FixType::kNone || buffer_.empty()) return;
  Eigen::Vector3d var = cfg_.fixed_var;
  if (fix != hal::FixType::kFixed) {
    if (last_nonfixed_fused_ &&
        to_seconds(stamp - *last_nonfixed_fused_) < cfg_.nonfixed_period_s) {
      ++stats_.rtk_skipped;
      return;
    }
    var = cfg_.float_var;
  } else if (had_fix_position_ && fixed_since_) {
    const double age = to_seconds(stamp - *fixed_since_);
    if (age < cfg_.fix_return_ramp_s)
      var *= 1 + (cfg_.fix_return_scale - 1) * (1 - age / cfg_.fix_return_ramp_s);
  }
  const auto i = slot(stamp);
  if (!i) return;
  const RtkMeasurement m{stamp, enu, var, rtk_rejections_in_a_row_ >= cfg_.force_after_rejections};
  if (const auto residual = apply_rtk(*i, m)) {
    buffer_[*i].rtk.push_back(m);
    repropagate(*i + 1);
    if (rtk_rejections_in_a_row_ >= cfg_.force_after_rejections) ++stats_.rtk_forced;
    ++stats_.rtk_fused;
    rtk_rejections_in_a_row_ = 0;
    had_fix_position_ = true;
    if (fix != hal::FixType::kFixed) last_nonfixed_fused_ = stamp;
    if (fix == hal::FixType::kFixed) {
      ++fixed_fused_in_a_row_;
      recent_rtk_residuals_.push_back(*residual);
      while (recent_rtk_residuals_.size() > static_cast<std::size_t>(cfg_.residual_window))
        recent_rtk_residuals_.pop_front();
    }
  } else {
    ++stats_.rtk_rejected;
    ++rtk_rejections_in_a_row_;
    fixed_fused_in_a_row_ = 0;
  }
}

std::optional<double> Eskf::apply_rtk(std::size_t i, const RtkMeasurement& m) {
  const Entry& e = buffer_[i];
  const double dt = std::clamp(to_seconds(m.stamp - e.stamp), 0.0, 0.05);
  const Eigen::Vector3d r = m.enu - (e.x.p + e.x.v * dt);
  Eigen::Matrix<double, 3, kErrorDim> H = Eigen::Matrix<double, 3, kErrorDim>::Zero();
  H.block<3, 3>(0, P_) = Eigen::Matrix3d::Identity();
  H.block<3, 3>(0, V_) = Eigen::Matrix3d::Identity() * dt;
  const Eigen::Matrix3d R = m.var.asDiagonal();
  if (!update<3>(i, r, H, R, cfg_.gate_rtk, m.force)) return std::nullopt;
  return r.norm();
}

PreflightResult Eskf::preflight(Time now, const PreflightConfig& c) const {
  auto no = [](std::string why) { return PreflightResult{false, std::move(why)}; };
  if (buffer_.empty()) return no("estimator not initialised: no IMU and VIO data yet");
  if (last_fix_ != hal::FixType::kFixed)
    return no(std::string("RTK not FIXED (fix ") + hal::fix_name(last_fix_) + ")");
  const double age = to_seconds(now - *last_fix_stamp_);
  if (age > c.max_fix_age_s) return no(fmt("RTK fix stale: last fix %.2f s ago", age));
  if (fixed_fused_in_a_row_ < c.min_fixed_fixes)
    return no(fmt("RTK FIXED for only %.0f consecutive fused fixes (need %.0f)",
                  fixed_fused_in_a_row_, c.min_fixed_fixes));
  const Entry& e = buffer_.back();
  const Eigen::VectorXd sd = e.P.diagonal().cwiseSqrt();
  const double ba = sd.segment<3>(BA).maxCoeff(), bg = sd.segment<3>(BG).maxCoeff();
  if (ba > c.max_accel_bias_std)
    return no(
        fmt("accelerometer bias not converged: std %.4f > %.4f m/s^2", ba, c.max_accel_bias_std));
  if (bg > c.max_gyro_bias_std)
    return no(fmt("gyro bias not converged: std %.5f > %.5f rad/s", bg, c.max_gyro_bias_std));
  const double ps = std::max(sd(P_), sd(P_ + 1));
  if (ps > c.max_position_std)
    return no(fmt("position uncertain: std %.3f > %.3f m", ps, c.max_position_std));
  double mean = 0;
  for (double d : recent_rtk_residuals_) mean += d;
  if (!recent_rtk_residuals_.empty()) mean /= static_cast<double>(recent_rtk_residuals_.size());
  if (mean > c.max_rtk_vio_disagreement)
    return no(fmt("VIO and RTK disagree: mean residual %.3f m > %.3f m", mean,
                  c.max_rtk_vio_disagreement));
  return {true, {}};
}

}  // namespace aerie::estimation
