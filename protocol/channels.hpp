// Every LCM channel name Aerie uses, defined once. Fleet-wide channels carry the agent id in the
// message; per-agent channels end in the agent id so an agent subscribes to its own only.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace aerie::channels {

// Fleet-wide
inline constexpr std::string_view kHeartbeat = "AERIE_HEARTBEAT";  // heartbeat_t, all nodes
inline constexpr std::string_view kAgentStatus = "AERIE_STATUS";   // agent_status_t
inline constexpr std::string_view kOdometry = "AERIE_ODOMETRY";    // odometry_t, 5 Hz each
inline constexpr std::string_view kAck = "AERIE_ACK";              // ack_t, agents -> gs
inline constexpr std::string_view kCommand = "AERIE_COMMAND";      // command_t, gs -> agents
inline constexpr std::string_view kObjectReport = "AERIE_OBJECT";  // object_report_t
inline constexpr std::string_view kRtcm = "AERIE_RTCM";            // rtcm_t, gs -> agents
// rtcm_relay_health_t, gs -> dashboards and recorder, 1 Hz
inline constexpr std::string_view kRtcmHealth = "AERIE_RTCM_HEALTH";
// command_t from the operator (sender header_t::OPERATOR) -> gs; never read by agents
inline constexpr std::string_view kOperatorCommand = "AERIE_OPERATOR_COMMAND";
// operator_reply_t, gs -> operator: the answer to each operator command
inline constexpr std::string_view kOperatorReply = "AERIE_OPERATOR_REPLY";
inline constexpr std::string_view kDropboxRequest = "AERIE_DROPBOX_REQUEST";  // agents -> gs
inline constexpr std::string_view kDropboxRelease = "AERIE_DROPBOX_RELEASE";  // agents -> gs
inline constexpr std::string_view kDropboxGrant = "AERIE_DROPBOX_GRANT";      // gs -> agents
inline constexpr std::string_view kDropboxDeny = "AERIE_DROPBOX_DENY";        // gs -> agents
inline constexpr std::string_view kSimClock = "AERIE_SIM_CLOCK";              // sim_clock_t
inline constexpr std::string_view kSimGroundTruth = "AERIE_SIM_TRUTH";        // sim only
inline constexpr std::string_view kSimEvent = "AERIE_SIM_EVENT";  // sim_event_t, sim only

// Per agent: mission_t from the ground station to agent `agent_id`.
inline constexpr std::string_view kMissionPrefix = "AERIE_MISSION_";
inline std::string mission(std::int32_t agent_id) {
  return std::string(kMissionPrefix) + std::to_string(agent_id);
}

// Per MAV, multi-process simulation only (sim/README.md, "Real-time multi-process mode"): the
// simulated HAL's sensor samples from aerie-sim to the agent of MAV `mav_id`, and the agent's HAL
// calls back. Each name is its prefix followed by the MAV id, e.g. AERIE_SIM_IMU_1.
inline constexpr std::string_view kSimImuPrefix = "AERIE_SIM_IMU_";              // sim_imu_t
inline constexpr std::string_view kSimVioPrefix = "AERIE_SIM_VIO_";              // sim_vio_t
inline constexpr std::string_view kSimGnssPrefix = "AERIE_SIM_GNSS_";            // sim_gnss_t
inline constexpr std::string_view kSimRangePrefix = "AERIE_SIM_RANGE_";          // sim_range_t
inline constexpr std::string_view kSimBatteryPrefix = "AERIE_SIM_BATTERY_";      // sim_battery_t
inline constexpr std::string_view kSimGripperPrefix = "AERIE_SIM_GRIPPER_";      // sim_gripper_t
inline constexpr std::string_view kSimAutopilotPrefix = "AERIE_SIM_AUTOPILOT_";  // sim_autopilot_t
inline constexpr std::string_view kSimActuatorPrefix = "AERIE_SIM_ACTUATOR_";    // agent -> sim
inline std::string with_id(std::string_view prefix, std::int32_t id) {
  return std::string(prefix) + std::to_string(id);
}
inline std::string sim_imu(std::int32_t mav_id) { return with_id(kSimImuPrefix, mav_id); }
inline std::string sim_vio(std::int32_t mav_id) { return with_id(kSimVioPrefix, mav_id); }
inline std::string sim_gnss(std::int32_t mav_id) { return with_id(kSimGnssPrefix, mav_id); }
inline std::string sim_range(std::int32_t mav_id) { return with_id(kSimRangePrefix, mav_id); }
inline std::string sim_battery(std::int32_t mav_id) { return with_id(kSimBatteryPrefix, mav_id); }
inline std::string sim_gripper(std::int32_t mav_id) { return with_id(kSimGripperPrefix, mav_id); }
inline std::string sim_autopilot(std::int32_t mav_id) {
  return with_id(kSimAutopilotPrefix, mav_id);
}
inline std::string sim_actuator(std::int32_t mav_id) { return with_id(kSimActuatorPrefix, mav_id); }

// Pattern (LCM regular expression) matching every Aerie channel.
inline constexpr std::string_view kAll = "AERIE_.*";

}  // namespace aerie::channels
