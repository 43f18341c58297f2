// The simulated backend of the agent's hardware interface (agent/hal/hal.hpp), and the node that
// publishes the simulator's clock and ground truth on the bus.
//
// SimHal: one per MAV. Its sensors sample the world's true state on their own executor timers at
// their configured rates, add noise, bias, drift and failures (each sensor has its own
// std::mt19937_64 seeded from the scenario seed, the MAV id and the sensor), and call the agent's
// handlers from those timer reactions. The GNSS receiver holds RTK FIXED only while RTCM frames
// with a valid CRC keep arriving through send_rtcm(); its fix changes are logged as world events.
#pragma once

#include <memory>
#include <random>

#include "agent/hal/hal.hpp"
#include "agent/hal/sim/camera_renderer.hpp"
#include "agent/hal/sim/frame_renderer.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/rtcm3.hpp"
#include "protocol/signing.hpp"
#include "sim/world.hpp"

namespace aerie::sim {

class SimHal final : public hal::Hal {
 public:
  // @pre world and executor outlive the HAL; the world has a MAV `mav_id`.
  // @throws std::invalid_argument when it has not.
  SimHal(World& world, Executor& ex, int mav_id);
  ~SimHal() override;

  void on_imu(Handler<hal::ImuSample> h) override { imu_handler_ = std::move(h); }
  void on_odometry(Handler<hal::VioOdometry> h) override { vio_handler_ = std::move(h); }
  void on_gnss(Handler<hal::GnssFix> h) override { gnss_handler_ = std::move(h); }
  void on_range(Handler<hal::RangeSample> h) override { range_handler_ = std::move(h); }
  void on_battery(Handler<hal::BatterySample> h) override { battery_handler_ = std::move(h); }
  void on_gripper(Handler<hal::GripperState> h) override { gripper_handler_ = std::move(h); }
  void on_camera(Handler<hal::CameraFrame> h) override { camera_handler_ = std::move(h); }
  // Starts the nadir camera (off by default): a frame rendered from the world state every
  // 1/rate_hz of simulated time from this call on, while a handler is set (the renderer is built
  // at the first such frame). The renderer's seed is camera_seed(scenario seed, MAV id), whatever
  // config.seed says; lighting follows the world's simulated time. Frames are stamped with the
  // executor's time (handlers run with now() == stamp). @throws std::invalid_argument unless
  // rate_hz > 0.
  void enable_camera(hal::CameraConfig config, double rate_hz, hal::CameraMount mount = {});
  // The same from a scenario camera (rate, renderer settings, mounting); ignores `enabled`.
  void enable_camera(const hal::CameraParams& params);

  void send_rtcm(std::span<const std::uint8_t> bytes) override;
  void command(const hal::AttitudeThrustCommand& cmd) override;
  bool arm(bool armed) override;
  bool armed() const override;
  void set_magnet(bool on) override;

  // For tests: the receiver's current fix state and the true sensor biases.
  hal::FixType fix() const { return fix_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  double vio_yaw_offset() const { return vio_yaw_; }
  const Eigen::Vector3d& vio_position_offset() const { return vio_offset_; }
  const rtcm3::FramerStats& rtcm_stats() const { return framer_.stats(); }

 private:
  const MavState& mav() const;
  Time stamp() const { return ex_.now(); }
  void sample_imu(double dt);
  void sample_vio(double dt);
  void sample_gnss(double dt);
  void sample_range();
  void sample_battery();
  void sample_gripper();

  World& world_;
  Executor& ex_;
  int id_;
  std::size_t index_;
  Time start_;
  Time world_epoch_;  // executor time of the world's simulated time zero
  std::mt19937_64 imu_rng_, vio_rng_, gnss_rng_, lidar_rng_, battery_rng_;
  Eigen::Vector3d accel_bias_, gyro_bias_;
  Eigen::Vector3d vio_offset_ = Eigen::Vector3d::Zero();  // odom position - true position
  Eigen::Vector3d vio_position_, vio_last_true_;
  std::optional<Eigen::Vector3d> imu_last_velocity_;  // [m/s] [enu] true, at the last sample
  double vio_yaw_ = 0;
  Eigen::Vector3d gnss_bias_ = Eigen::Vector3d::Zero();
  hal::FixType fix_ = hal::FixType::kSingle;
  std::optional<Time> last_rtcm_;
  std::optional<Time> corrections_since_;  // start of the current run of fresh corrections
  rtcm3::Framer framer_;
  Handler<hal::ImuSample> imu_handler_;
  Handler<hal::VioOdometry> vio_handler_;
  Handler<hal::GnssFix> gnss_handler_;
  Handler<hal::RangeSample> range_handler_;
  Handler<hal::BatterySample> battery_handler_;
  Handler<hal::GripperState> gripper_handler_;
  Handler<hal::CameraFrame> camera_handler_;
  hal::CameraMount camera_mount_;
  std::unique_ptr<hal::FrameRenderer> camera_;  // in the timer's reaction (deterministic)
  TimerHandle camera_timer_;
  TimerHandle imu_timer_, vio_timer_, gnss_timer_, range_timer_, battery_timer_, gripper_timer_;
};

// The camera-visible bodies of a world (objects not carried, the drop box, the platform).
hal::CameraScene scene_from_world(const World& world);

// Publishes sim_clock_t (AERIE_SIM_CLOCK) and sim_ground_truth_t (AERIE_SIM_TRUTH) of `world` on
// the bus at the scenario's clock and truth rates, and each of the world's events as a
// sim_event_t (AERIE_SIM_EVENT) just before the first clock message after it (sim_ground_truth_t
// also carries the world's start time and seed, and each object's carrier, for cameras rendered in
// agent processes) (executor time; in real time the executor runs the world `rate` times faster
// than the wall, see World::start). sim_clock_t.sim_utime is the executor's time at the world's
// start plus the world's simulated time.
class WorldPublisher {
 public:
  // @param rate the speed factor reported in sim_clock_t (0: as fast as possible).
  // sim_clock_t is signed by `signer` (the simulator's key, header_t::SIMULATOR).
  // @pre world, bus, ex and signer outlive the publisher.
  WorldPublisher(const World& world, Bus& bus, Executor& ex, const Signer& signer, double rate);
  ~WorldPublisher();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerie::sim
