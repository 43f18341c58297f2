// The estimator as a node: subscribes to the HAL's IMU, VIO and GNSS streams (their handlers run
// as reactions of the agent's executor), converts GNSS fixes to `enu` with the shared LocalFrame,
// feeds the ESKF, and hands every estimate (one per IMU sample, 200 Hz on the sim HAL) to
// `on_estimate`. It never sleeps and owns no thread.
#pragma once

#include <functional>
#include <optional>

#include "agent/estimation/eskf.hpp"
#include "agent/hal/hal.hpp"
#include "protocol/executor.hpp"
#include "protocol/geodesy.hpp"

namespace aerie::estimation {

class EstimatorNode {
 public:
  // @pre hal and ex outlive the node. Takes over the HAL's imu, odometry and gnss handlers.
  EstimatorNode(hal::Hal& hal, Executor& ex, LocalFrame frame, EskfConfig config = {});
  ~EstimatorNode();
  EstimatorNode(const EstimatorNode&) = delete;
  EstimatorNode& operator=(const EstimatorNode&) = delete;

  // Called with every estimate (from the IMU reaction).
  std::function<void(const Estimate&)> on_estimate;
  // Each sample after the estimator has seen it (the HAL has one handler per stream).
  std::function<void(const hal::VioOdometry&)> on_odometry;
  std::function<void(const hal::ImuSample&)> on_imu;
  std::function<void(const hal::GnssFix&)> on_gnss;

  // The latest estimate, once initialised.
  const std::optional<Estimate>& latest() const { return latest_; }
  // The pre-take-off consistency check at the executor's current time.
  PreflightResult preflight(const PreflightConfig& c = {}) const;
  const Eskf& filter() const { return eskf_; }
  hal::FixType fix() const { return fix_; }

 private:
  hal::Hal& hal_;
  Executor& ex_;
  LocalFrame frame_;
  Eskf eskf_;
  std::optional<Estimate> latest_;
  hal::FixType fix_ = hal::FixType::kNone;
};

}  // namespace aerie::estimation
