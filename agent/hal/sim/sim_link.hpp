// The wire form of the simulated HAL (agent/hal/hal.hpp) in multi-process runs: conversions
// between the HAL's samples and commands and the sim_*_t messages (protocol/msgs), shared by the
// simulator's HalServer and the agent's RemoteHal. Values are copied exactly (doubles as doubles),
// so a sample read back is the sample sent, except that stamps travel in the protocol's whole
// microseconds: a stamp off the microsecond grid (the 30 Hz VIO: 33 333 333 ns period) arrives
// truncated, less than 1 us early. Matrices travel row-major. See sim/README.md.
#pragma once

#include <cstdint>
#include <span>

#include "aerie_msgs/sim_actuator_t.hpp"
#include "aerie_msgs/sim_battery_t.hpp"
#include "aerie_msgs/sim_gnss_t.hpp"
#include "aerie_msgs/sim_gripper_t.hpp"
#include "aerie_msgs/sim_imu_sample_t.hpp"
#include "aerie_msgs/sim_range_t.hpp"
#include "aerie_msgs/sim_vio_t.hpp"
#include "agent/hal/hal.hpp"

namespace aerie::hal::sim_link {

// Sensors. to_msg leaves header to the Publisher, which stamps header.utime with the publishing
// executor's clock: the simulator publishes in the sampling reaction, so header.utime is the
// sample's stamp. from_msg takes the stamp from header.utime (IMU: from each sample's utime).
aerie_msgs::sim_imu_sample_t to_msg(const hal::ImuSample& s);
hal::ImuSample from_msg(const aerie_msgs::sim_imu_sample_t& m);
aerie_msgs::sim_vio_t to_msg(const hal::VioOdometry& o, std::int32_t mav_id);
hal::VioOdometry from_msg(const aerie_msgs::sim_vio_t& m);
aerie_msgs::sim_gnss_t to_msg(const hal::GnssFix& g, std::int32_t mav_id);
hal::GnssFix from_msg(const aerie_msgs::sim_gnss_t& m);
aerie_msgs::sim_range_t to_msg(const hal::RangeSample& r, std::int32_t mav_id);
hal::RangeSample from_msg(const aerie_msgs::sim_range_t& m);
aerie_msgs::sim_battery_t to_msg(const hal::BatterySample& b, std::int32_t mav_id);
hal::BatterySample from_msg(const aerie_msgs::sim_battery_t& m);
aerie_msgs::sim_gripper_t to_msg(const hal::GripperState& g, std::int32_t mav_id);
hal::GripperState from_msg(const aerie_msgs::sim_gripper_t& m);

// Actuation: one sim_actuator_t per HAL call.
aerie_msgs::sim_actuator_t attitude_msg(const hal::AttitudeThrustCommand& c, std::int32_t mav_id);
hal::AttitudeThrustCommand attitude_from_msg(const aerie_msgs::sim_actuator_t& m);
aerie_msgs::sim_actuator_t switch_msg(std::int8_t kind, bool on, std::int32_t mav_id);
// @pre bytes.size() <= INT32_MAX.
aerie_msgs::sim_actuator_t rtcm_msg(std::span<const std::uint8_t> bytes, std::int32_t mav_id);

// Not a HAL call: the sim backend's camera driver (which renders in the agent process) is done
// with every frame up to header.utime, for the simulator's back-pressure (sim_actuator_t.lcm).
inline constexpr std::int8_t kKindCameraDone = aerie_msgs::sim_actuator_t::KIND_RTCM + 1;
aerie_msgs::sim_actuator_t camera_done_msg(std::int32_t mav_id);

}  // namespace aerie::hal::sim_link
