// Content checks of received messages: the one place that decides whether the values of a decoded
// message are plausible enough for a node to use. The typed subscriptions (message_io.hpp) apply
// check_message() to every message after decoding and before signature verification, so a
// handler never sees a NaN position, an enum value outside its constants, an agent id outside
// 1..MAX_AGENT or a mission with a million waypoints.
//
// What is checked (every limit below, per field):
//   - every floating-point value is finite, except where the message defines NaN as a value
//     (waypoint_t.yaw: "keep current heading") or declares the field meaningless (sim_range_t.range
//     when !valid, sim_gnss_t's position with fix NONE);
//   - positions in the shared `enu` frame (and the VIO's `odom` frame) lie within
//     kMaxOffsetFromOrigin of the origin on each axis; velocities, rates, accelerations, altitudes,
//     speeds, voltages and probabilities within the physical ranges below;
//   - enum fields hold one of their constants; agent ids are 1..header_t::MAX_AGENT (commands may
//     also target FLEET);
//   - counts are bounded (waypoints, polygon vertices, holes, keep-outs, regions, IMU samples,
//     bodies) and indices lie inside what they index;
//   - quaternions have unit norm (within kQuaternionNormTolerance), covariance diagonals are not
//     negative, RTCM frames are one whole RTCM 3 frame.
// Who sent a message, and when, is not judged here (signing.hpp and the receivers' acceptance
// policies are): header.sender, header.utime and header.seq are not checked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "aerie_msgs/all_types.hpp"

namespace aerie {

namespace message_limits {
// [m] largest |east|, |north| or |up| of a position in `enu` (or `odom`) that is accepted. An
// arena is at most coverage::kMaxArenaExtent (2 km) across and centred on the origin; this leaves
// room for launch points, transits and VIO drift while refusing absurd values (1e12 m).
inline constexpr double kMaxOffsetFromOrigin = 10'000;
// [m/s] largest speed of a body (a MAV, an object carried by one).
inline constexpr double kMaxSpeed = 100;
// [rad/s] largest angular rate (a tumbling crash included).
inline constexpr double kMaxAngularRate = 1'000;
// [m/s^2] largest specific force an IMU reports (an impact included).
inline constexpr double kMaxAcceleration = 10'000;
// [m] largest exploration altitude of a mission (above the enu origin).
inline constexpr double kMaxAltitude = 1'000;
// [m/s] [m/s^2] largest cruise speed and acceleration limit of a mission or a waypoint.
inline constexpr double kMaxMissionSpeed = 50;
inline constexpr double kMaxMissionAcceleration = 50;
// [-] largest number of waypoints of a mission.
inline constexpr std::int32_t kMaxWaypoints = 20'000;
// [-] largest number of vertices of one polygon (the planner's own bound).
inline constexpr std::int32_t kMaxPolygonVertices = 2'000;
// [-] largest number of holes of a region, keep-outs of an arena, regions of a mission.
inline constexpr std::int32_t kMaxHoles = 256;
inline constexpr std::int32_t kMaxKeepouts = 256;
inline constexpr std::int32_t kMaxRegions = 256;
// [-] largest number of IMU samples in one sim_imu_t and of bodies in one sim_ground_truth_t.
inline constexpr std::int32_t kMaxImuSamples = 1'000;
inline constexpr std::int32_t kMaxBodies = 10'000;
// [V] largest battery voltage; [A] largest current drawn.
inline constexpr double kMaxBatteryVoltage = 100;
inline constexpr double kMaxBatteryCurrent = 1'000;
// [m] largest |height| of a WGS84 point above the ellipsoid.
inline constexpr double kMaxHeight = 100'000;
// [-] allowed deviation of a quaternion's norm from 1.
inline constexpr double kQuaternionNormTolerance = 1e-3;
// [-] largest simulated-to-wall time ratio of a sim_clock_t.
inline constexpr double kMaxClockRate = 10'000;
// [bytes] an RTCM 3 frame: 3 header bytes, at most 1023 payload bytes, 3 CRC bytes.
inline constexpr std::int32_t kMinRtcmFrame = 6;
inline constexpr std::int32_t kMaxRtcmFrame = 1'029;
}  // namespace message_limits

// What is wrong with a message's content, naming the field and the value ("position.x = nan is
// not finite"); empty when the message passes. One overload per message type of aerie_msgs
// (the typed subscriptions do not compile for a type without one). Never throws.
std::string check_message(const aerie_msgs::ack_t& m);
std::string check_message(const aerie_msgs::agent_status_t& m);
std::string check_message(const aerie_msgs::command_t& m);
std::string check_message(const aerie_msgs::dropbox_deny_t& m);
std::string check_message(const aerie_msgs::dropbox_grant_t& m);
std::string check_message(const aerie_msgs::dropbox_release_t& m);
std::string check_message(const aerie_msgs::dropbox_request_t& m);
std::string check_message(const aerie_msgs::heartbeat_t& m);
std::string check_message(const aerie_msgs::mission_t& m);
std::string check_message(const aerie_msgs::object_report_t& m);
std::string check_message(const aerie_msgs::odometry_t& m);
std::string check_message(const aerie_msgs::operator_reply_t& m);
std::string check_message(const aerie_msgs::rtcm_relay_health_t& m);
std::string check_message(const aerie_msgs::rtcm_t& m);
std::string check_message(const aerie_msgs::sim_actuator_t& m);
std::string check_message(const aerie_msgs::sim_autopilot_t& m);
std::string check_message(const aerie_msgs::sim_battery_t& m);
std::string check_message(const aerie_msgs::sim_clock_t& m);
std::string check_message(const aerie_msgs::sim_event_t& m);
std::string check_message(const aerie_msgs::sim_gnss_t& m);
std::string check_message(const aerie_msgs::sim_gripper_t& m);
std::string check_message(const aerie_msgs::sim_ground_truth_t& m);
std::string check_message(const aerie_msgs::sim_imu_t& m);
std::string check_message(const aerie_msgs::sim_range_t& m);
std::string check_message(const aerie_msgs::sim_vio_t& m);

// An `enu` position check shared with receivers that hold positions of their own: empty when
// (x, y, z) are finite and within kMaxOffsetFromOrigin on each axis, else what is wrong, the
// value named `what`.
std::string check_enu_position(double x, double y, double z, const std::string& what);

}  // namespace aerie
