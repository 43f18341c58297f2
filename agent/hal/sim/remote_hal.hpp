// The agent's end of the simulated HAL in multi-process runs: a hal::Hal whose sensors are the
// sim_*_t messages aerie-sim's HalServer (sim/hal_server.hpp) publishes for one MAV, and whose
// commands go back to it as sim_actuator_t. The agent cannot tell it from SimHal except through
// timing: the samples (values and stamps, to the microsecond) are the SimHal's, delivered after
// the bus latency, and the simulator applies commands a bus latency after they are given.
//
// Time: the HAL runs on a SimClockExecutor. Before a sample reaches its handler the executor is
// advanced to the sample's stamp (so timers due by then have fired, and the handler sees
// now() == stamp), which makes the sensor stream itself the agent's clock between sim_clock_t
// messages. A sample older than the executor's clock (the earlier samples of a batched IMU
// message, or one overtaken by another stream) is delivered at once, late (now() > stamp), and
// counted as late. Messages not newer (header.seq) than the last one on their channel are
// dropped and counted; seq gaps are counted as lost.
//
// Arming: arm() returns at once what the simulated autopilot will answer, from its last reported
// state (false after a crash or with an empty battery), and armed() reports the requested state
// until the simulator has acknowledged the request (sim_autopilot_t.applied_seq), then the
// simulator's state (a crash disarms within one autopilot period plus the bus latency). A request
// the simulator has not applied kArmRetry (simulated time) after it was made is sent again, so an
// agent that arms before aerie-sim is up, or whose request was lost, still arms.
//
// The camera: frames never cross the bus. A CameraSource attached with attach_camera() (a
// RemoteCamera, remote_camera.hpp, library aerie_hal_sim_camera, which renders in this process
// from the published world state) receives the on_camera() handler; without one no frame is
// delivered.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "aerie_msgs/sim_actuator_t.hpp"
#include "agent/hal/hal.hpp"
#include "protocol/bus.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/sim_clock_executor.hpp"

namespace aerie::hal {

// Something that delivers a HAL's camera frames (kept out of this library, aerie_hal_sim, which
// needs no OpenCV).
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // Replaces the frame handler (an empty one stops delivery).
  virtual void on_camera(hal::Hal::Handler<hal::CameraFrame> handler) = 0;
};

class RemoteHal final : public hal::Hal {
 public:
  AERIE_NESTED_ENUM(Stream, std::uint8_t, kImu, kVio, kGnss, kRange, kBattery, kGripper,
                    kAutopilot);
  static constexpr std::size_t kStreams = static_cast<std::size_t>(Stream::kAutopilot) + 1;

  struct StreamStats {
    std::uint64_t messages = 0;  // received and decoded
    std::uint64_t samples = 0;   // delivered (IMU: samples, others: messages)
    std::uint64_t lost = 0;      // header.seq gaps
    std::uint64_t dropped = 0;   // duplicate or out of order: seq not newer than the last
    std::uint64_t late = 0;      // delivered with a stamp older than the executor's clock
    Time last_stamp{};           // newest delivered sample
  };

  // @pre bus and ex outlive the HAL; the bus dispatches on ex's driver (see SimClockExecutor).
  RemoteHal(Bus& bus, SimClockExecutor& ex, int mav_id);
  ~RemoteHal() override;
  RemoteHal(const RemoteHal&) = delete;
  RemoteHal& operator=(const RemoteHal&) = delete;

  void on_imu(Handler<hal::ImuSample> h) override { imu_handler_ = std::move(h); }
  void on_odometry(Handler<hal::VioOdometry> h) override { vio_handler_ = std::move(h); }
  void on_gnss(Handler<hal::GnssFix> h) override { gnss_handler_ = std::move(h); }
  void on_range(Handler<hal::RangeSample> h) override { range_handler_ = std::move(h); }
  void on_battery(Handler<hal::BatterySample> h) override { battery_handler_ = std::move(h); }
  void on_gripper(Handler<hal::GripperState> h) override { gripper_handler_ = std::move(h); }
  // Passed on to the attached camera source (kept for one attached later).
  void on_camera(Handler<hal::CameraFrame> h) override;
  // Frames come from `source` from now on (nullptr: none); it gets the current handler.
  // @pre source outlives the HAL or is detached (attach_camera(nullptr)) before it goes.
  void attach_camera(CameraSource* source);
  // The attached camera source is done with every frame up to simulated time `stamp` (drawn and
  // handed over, or skipped): sim_actuator_t of kind sim_link::kKindCameraDone stamped `stamp`, for
  // the simulator's back-pressure. Stamps not after the last one reported are not sent.
  void camera_done(Time stamp);

  // Sent in chunks of at most kRtcmChunk bytes.
  void send_rtcm(std::span<const std::uint8_t> bytes) override;
  void command(const hal::AttitudeThrustCommand& cmd) override;
  bool arm(bool armed) override;
  bool armed() const override;
  void set_magnet(bool on) override;

  static constexpr std::size_t kRtcmChunk = 4096;

  int mav_id() const { return id_; }
  const StreamStats& stats(Stream s) const { return stats_[static_cast<std::size_t>(s)]; }
  // Actuator messages sent, and those the transport refused.
  std::uint64_t sent() const { return sent_; }
  std::uint64_t send_failures() const { return send_failures_; }
  // Arm requests sent again because the simulator had not applied them after kArmRetry.
  std::uint64_t arm_retries() const { return arm_retries_; }
  static constexpr Duration kArmRetry = std::chrono::milliseconds(200);  // [sim]
  // One line: messages, samples, lost and dropped per stream.
  std::string stats_line() const;

 private:
  struct Impl;
  bool send(aerie_msgs::sim_actuator_t& m);
  void send_arm(bool armed);

  int id_;
  SimClockExecutor& ex_;
  std::unique_ptr<Impl> impl_;
  std::array<StreamStats, kStreams> stats_{};
  std::uint64_t sent_ = 0, send_failures_ = 0;
  // Autopilot state as last reported, and the request not yet acknowledged.
  bool sim_armed_ = false, can_arm_ = true;
  std::int64_t pending_seq_ = 0;
  Time pending_since_{};
  bool requested_armed_ = false;
  std::uint64_t arm_retries_ = 0;
  Handler<hal::ImuSample> imu_handler_;
  Handler<hal::VioOdometry> vio_handler_;
  Handler<hal::GnssFix> gnss_handler_;
  Handler<hal::RangeSample> range_handler_;
  Handler<hal::BatterySample> battery_handler_;
  Handler<hal::GripperState> gripper_handler_;
  Handler<hal::CameraFrame> camera_handler_;
  CameraSource* camera_ = nullptr;
  Time camera_done_{};
};

}  // namespace aerie::hal
