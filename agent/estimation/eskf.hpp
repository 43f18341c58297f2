// Error-state EKF of the MAV's own state in the shared `enu` frame, at IMU rate.
//
// Nominal state: position p and velocity v [enu], attitude q (enu <- body), accelerometer and
// gyro biases ba, bg [body]; plus the VIO frame's offset from enu: odom = Rz(psi) * enu + t, with
// t [m] and psi [rad] random walks (the VIO drifts in position and yaw; estimating its offset
// keeps that drift out of the estimate). Error state: 15 core dimensions (dp, dv, dtheta body,
// dba, dbg) followed by 4 offset dimensions (dt, dpsi): 19 in all.
//
// Measurements: VIO position, velocity and attitude (in odom, through the offset), RTK position
// (WGS84 converted to enu by the caller or by EstimatorNode) with the covariance by fix type.
// Each is chi-square gated on its Mahalanobis distance. A measurement stamped before the latest
// IMU sample is applied to the buffered state at its stamp and the later IMU samples are
// re-propagated (delayed measurements); older than the buffer, it is dropped and counted.
//
// Assumption: the odom frame is gravity-aligned and its initial heading is enu's to within
// `initial_odom_yaw_std` (the VIO starts on the autopilot's heading); RTK makes it observable in
// flight.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "agent/hal/hal.hpp"
#include "protocol/time.hpp"

namespace aerie::estimation {

inline constexpr int kErrorDim = 19;  // 15 core + odom offset (3 position, 1 yaw)
using ErrorCov = Eigen::Matrix<double, kErrorDim, kErrorDim>;

struct EskfConfig {
  // IMU noise, per sample (as the HAL delivers it) and random walks.
  double accel_noise_std = 0.03;      // [m/s^2]
  double gyro_noise_std = 0.003;      // [rad/s]
  double accel_bias_walk = 0.002;     // [m/s^2/sqrt(s)]
  double gyro_bias_walk = 0.0002;     // [rad/s/sqrt(s)]
  double odom_position_walk = 0.015;  // [m/sqrt(s)] VIO origin drift
  double odom_yaw_walk = 0.001;       // [rad/sqrt(s)] VIO yaw drift
  // Initial uncertainty.
  double initial_position_std = 10.0;   // [m] until the first GNSS fix
  double initial_velocity_std = 0.5;    // [m/s]
  double initial_tilt_std = 0.05;       // [rad]
  double initial_odom_yaw_std = 0.05;   // [rad]
  double initial_accel_bias_std = 0.1;  // [m/s^2]
  double initial_gyro_bias_std = 0.01;  // [rad/s]
  // RTK measurement covariance by fix type [m^2] east, north, up.
  Eigen::Vector3d fixed_var{0.0049, 0.0049, 0.01};
  Eigen::Vector3d float_var{25, 25, 64};  // float and single
  // Float/single errors are correlated over tens of seconds: fuse at most one per period.
  double nonfixed_period_s = 1.0;
  // After a return to FIXED, the RTK covariance starts `fix_return_scale` times larger and
  // falls linearly to nominal over `fix_return_ramp_s` (spreads the correction, no jump).
  double fix_return_scale = 30.0;
  double fix_return_ramp_s = 5.0;
  // Chi-square gates (99.9 %) and the rejections after which a measurement is fused anyway with
  // its covariance inflated onto the gate (so a long outage cannot lock the filter out).
  double gate_rtk = 16.27;  // 3 dof
  double gate_vio = 27.88;  // 9 dof
  int force_after_rejections = 10;
  // VIO covariance floors [m^2], [rad^2], [m^2/s^2].
  double vio_position_var_min = 1e-4;
  double vio_rotation_var_min = 1e-5;
  double vio_velocity_var_min = 4e-4;
  double buffer_s = 1.0;  // [s] of IMU history kept for delayed measurements
  // FIXED fixes whose residuals the pre-flight check's RTK/VIO agreement averages.
  int residual_window = 20;
};

// One output of the filter (at every IMU sample).
struct Estimate {
  Time stamp;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // [m] [enu]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // [m/s] [enu]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // enu <- body
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();             // [m/s^2] [body]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();              // [rad/s] [body]
  Eigen::Vector3d odom_offset = Eigen::Vector3d::Zero();            // [m] t
  double odom_yaw = 0;                                              // [rad] psi
  Eigen::Matrix3d position_cov = Eigen::Matrix3d::Identity();       // [m^2]
};

struct Stats {
  long imu = 0, vio_fused = 0, vio_rejected = 0, rtk_fused = 0, rtk_rejected = 0;
  long rtk_forced = 0, delayed = 0, too_old = 0, rtk_skipped = 0;
};

// The pre-take-off consistency check's thresholds and answer.
struct PreflightConfig {
  double max_fix_age_s = 0.5;              // the last RTK fix is FIXED and this fresh
  double max_accel_bias_std = 0.03;        // [m/s^2] every axis
  double max_gyro_bias_std = 0.002;        // [rad/s] every axis
  double max_position_std = 0.1;           // [m] horizontal
  double max_rtk_vio_disagreement = 0.25;  // [m] mean |RTK - estimate| over the last fixes
  int min_fixed_fixes = 20;                // consecutive FIXED fixes fused, none rejected
};

struct PreflightResult {
  bool ok = false;
  std::string reason;  // empty when ok; otherwise why take-off is refused
};

class Eskf {
 public:
  explicit Eskf(EskfConfig config = {});

  // Propagates with one IMU sample. Returns the estimate at its stamp once initialised.
  std::optional<Estimate> add_imu(const hal::ImuSample& s);
  // VIO pose and velocity in odom. The first one (with an IMU sample) initialises the filter.
  void add_vio(const hal::VioOdometry& o);
  // An RTK position already in enu. kNone is only remembered (loss of fix).
  void add_rtk(Time stamp, const Eigen::Vector3d& enu, hal::FixType fix);

  bool initialized() const { return !buffer_.empty(); }
  // @pre initialized().
  Estimate estimate() const;
  const Stats& stats() const { return stats_; }
  PreflightResult preflight(Time now, const PreflightConfig& c = {}) const;
  const ErrorCov& covariance() const;

 private:
  struct Nominal {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    double psi = 0;
  };
  struct RtkMeasurement {
    Time stamp;
    Eigen::Vector3d enu;
    Eigen::Vector3d var;
    bool force;
  };
  struct Entry {
    Time stamp;
    Nominal x;
    ErrorCov P;
    hal::ImuSample imu;  // the sample that propagated to this entry
    // Measurements fused at this entry, in arrival order: re-applied when a delayed measurement
    // makes the entry's state be re-propagated.
    std::vector<hal::VioOdometry> vio;
    std::vector<RtkMeasurement> rtk;
  };

  void propagate(const Nominal& x0, const ErrorCov& P0, const hal::ImuSample& u, double dt,
                 Nominal& x, ErrorCov& P) const;
  // Finds the entry for a measurement stamp; nullopt (and counted) when too old.
  std::optional<std::size_t> slot(Time stamp);
  // Kalman update of entry i with residual r, Jacobian H, covariance R (entry i only).
  template <int M>
  bool update(std::size_t i, const Eigen::Matrix<double, M, 1>& r,
              const Eigen::Matrix<double, M, kErrorDim>& H, Eigen::Matrix<double, M, M> R,
              double gate, bool force);
  bool apply_vio(std::size_t i, const hal::VioOdometry& o, bool force);
  // Returns the residual norm when fused.
  std::optional<double> apply_rtk(std::size_t i, const RtkMeasurement& m);
  // Re-propagates entries from `from` on, re-applying their recorded measurements.
  void repropagate(std::size_t from);
  void initialize(const hal::VioOdometry& o);

  EskfConfig cfg_;
  std::deque<Entry> buffer_;
  std::optional<hal::ImuSample> last_imu_;
  Stats stats_;
  // RTK bookkeeping.
  hal::FixType last_fix_ = hal::FixType::kNone;
  std::optional<Time> last_fix_stamp_, fixed_since_, last_nonfixed_fused_;
  bool had_fix_position_ = false;
  int rtk_rejections_in_a_row_ = 0, vio_rejections_in_a_row_ = 0;
  int fixed_fused_in_a_row_ = 0;
  std::deque<double> recent_rtk_residuals_;  // [m] |RTK - predicted| of FIXED fixes
};

}  // namespace aerie::estimation
