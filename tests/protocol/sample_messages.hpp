// A filled-in instance of every message type, from a seeded generator, for round-trip and
// robustness tests. A new .lcm type without a sample here fails to compile the message tests.
#pragma once

#include <cstring>
#include <random>
#include <string>

#include "aerie_msgs/all_types.hpp"

namespace aerie::test {

using Rng = std::mt19937_64;

template <class T>
T sample(Rng& rng);

inline double real(Rng& rng) { return std::uniform_real_distribution<double>(-1e3, 1e3)(rng); }
inline std::int64_t integer(Rng& rng, std::int64_t lo, std::int64_t hi) {
  return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}
inline std::string text(Rng& rng) {
  std::string s(static_cast<std::size_t>(integer(rng, 0, 40)), ' ');
  for (char& c : s) c = static_cast<char>(integer(rng, 'a', 'z'));
  return s;
}
template <std::size_t N>
void fill(double (&a)[N], Rng& rng) {
  for (double& v : a) v = real(rng);
}

template <>
inline aerie_msgs::header_t sample(Rng& rng) {
  aerie_msgs::header_t h;
  h.utime = integer(rng, 0, INT64_MAX / 2);
  h.sender = static_cast<std::int32_t>(integer(rng, 1, 1002));
  h.seq = integer(rng, 1, INT64_MAX / 2);
  return h;
}
template <>
inline aerie_msgs::signature_t sample(Rng& rng) {
  aerie_msgs::signature_t s;
  for (auto& b : s.ed25519) b = static_cast<std::uint8_t>(integer(rng, 0, 255));
  return s;
}
#define AERIE_ENUM_SAMPLE(T, HI)                             \
  template <>                                                \
  inline aerie_msgs::T sample(Rng& rng) {                    \
    aerie_msgs::T e;                                         \
    e.value = static_cast<std::int8_t>(integer(rng, 0, HI)); \
    return e;                                                \
  }
AERIE_ENUM_SAMPLE(mission_state_t, 12)
AERIE_ENUM_SAMPLE(rtk_fix_t, 3)
AERIE_ENUM_SAMPLE(estimator_health_t, 3)
AERIE_ENUM_SAMPLE(command_kind_t, 5)
AERIE_ENUM_SAMPLE(object_color_t, 5)
AERIE_ENUM_SAMPLE(sim_event_kind_t, 12)
#undef AERIE_ENUM_SAMPLE

template <>
inline aerie_msgs::vec3_t sample(Rng& rng) {
  return aerie_msgs::vec3_t{real(rng), real(rng), real(rng)};
}
template <>
inline aerie_msgs::polygon_t sample(Rng& rng) {
  aerie_msgs::polygon_t p;
  p.num_points = static_cast<std::int32_t>(integer(rng, 3, 12));
  for (int i = 0; i < p.num_points; ++i) {
    p.east.push_back(real(rng));
    p.north.push_back(real(rng));
  }
  return p;
}
template <>
inline aerie_msgs::region_t sample(Rng& rng) {
  aerie_msgs::region_t r;
  r.outer = sample<aerie_msgs::polygon_t>(rng);
  r.num_holes = static_cast<std::int32_t>(integer(rng, 0, 3));
  for (int i = 0; i < r.num_holes; ++i) r.holes.push_back(sample<aerie_msgs::polygon_t>(rng));
  return r;
}
template <>
inline aerie_msgs::waypoint_t sample(Rng& rng) {
  return aerie_msgs::waypoint_t{sample<aerie_msgs::vec3_t>(rng), real(rng), real(rng)};
}
template <>
inline aerie_msgs::heartbeat_t sample(Rng& rng) {
  aerie_msgs::heartbeat_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.role = static_cast<std::int8_t>(integer(rng, 0, 3));
  m.uptime = real(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::agent_status_t sample(Rng& rng) {
  aerie_msgs::agent_status_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.mission_state = sample<aerie_msgs::mission_state_t>(rng);
  m.mission_id = integer(rng, 0, 1000);
  m.battery_voltage = real(rng);
  m.battery_remaining = real(rng);
  m.rtk_fix = sample<aerie_msgs::rtk_fix_t>(rng);
  m.rtk_satellites = static_cast<std::int16_t>(integer(rng, 0, 40));
  m.rtk_correction_age = real(rng);
  m.estimator_health = sample<aerie_msgs::estimator_health_t>(rng);
  m.waypoint_index = static_cast<std::int32_t>(integer(rng, 0, 100));
  m.waypoint_count = static_cast<std::int32_t>(integer(rng, 0, 100));
  m.objects_carried = static_cast<std::int16_t>(integer(rng, 0, 1));
  m.objects_delivered = static_cast<std::int16_t>(integer(rng, 0, 10));
  m.autonomous_fallback = integer(rng, 0, 1) == 1;
  m.detail = text(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::odometry_t sample(Rng& rng) {
  aerie_msgs::odometry_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.position = sample<aerie_msgs::vec3_t>(rng);
  fill(m.orientation, rng);
  m.velocity = sample<aerie_msgs::vec3_t>(rng);
  m.angular_velocity = sample<aerie_msgs::vec3_t>(rng);
  fill(m.pose_covariance, rng);
  fill(m.twist_covariance, rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::arena_t sample(Rng& rng) {
  aerie_msgs::arena_t m;
  m.origin_latitude = real(rng) / 20;
  m.origin_longitude = real(rng) / 10;
  m.origin_height = real(rng);
  m.boundary = sample<aerie_msgs::region_t>(rng);
  m.num_keepouts = static_cast<std::int32_t>(integer(rng, 0, 4));
  for (int i = 0; i < m.num_keepouts; ++i) m.keepouts.push_back(sample<aerie_msgs::polygon_t>(rng));
  m.dropbox = sample<aerie_msgs::vec3_t>(rng);
  m.dropping_zone = sample<aerie_msgs::polygon_t>(rng);
  return m;
}
template <>
inline aerie_msgs::mission_t sample(Rng& rng) {
  aerie_msgs::mission_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.mission_id = integer(rng, 1, 1000);
  m.arena = sample<aerie_msgs::arena_t>(rng);
  m.num_regions = static_cast<std::int32_t>(integer(rng, 1, 3));
  for (int i = 0; i < m.num_regions; ++i) m.regions.push_back(sample<aerie_msgs::region_t>(rng));
  m.launch = sample<aerie_msgs::vec3_t>(rng);
  m.altitude = real(rng);
  m.speed = real(rng);
  m.acceleration = real(rng);
  m.num_waypoints = static_cast<std::int32_t>(integer(rng, 0, 50));
  for (int i = 0; i < m.num_waypoints; ++i)
    m.waypoints.push_back(sample<aerie_msgs::waypoint_t>(rng));
  m.start_index = static_cast<std::int32_t>(integer(rng, 0, 50));
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::ack_t sample(Rng& rng) {
  aerie_msgs::ack_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.subject = static_cast<std::int8_t>(integer(rng, 0, 1));
  m.ref_id = integer(rng, 1, 1000);
  m.accepted = integer(rng, 0, 1) == 1;
  m.reason = text(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::command_t sample(Rng& rng) {
  aerie_msgs::command_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.target = static_cast<std::int32_t>(integer(rng, -1, 16));
  m.command_id = integer(rng, 1, 1000);
  m.kind = sample<aerie_msgs::command_kind_t>(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::dropbox_request_t sample(Rng& rng) {
  aerie_msgs::dropbox_request_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.request_id = integer(rng, 1, 1000);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::dropbox_grant_t sample(Rng& rng) {
  aerie_msgs::dropbox_grant_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.request_id = integer(rng, 1, 1000);
  m.fencing_token = integer(rng, 1, 1000);
  m.lease_expiry_utime = integer(rng, 0, INT64_MAX / 2);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::dropbox_release_t sample(Rng& rng) {
  aerie_msgs::dropbox_release_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.fencing_token = integer(rng, 1, 1000);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::dropbox_deny_t sample(Rng& rng) {
  aerie_msgs::dropbox_deny_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.request_id = integer(rng, 1, 1000);
  m.fencing_token = integer(rng, 1, 1000);
  m.reason = static_cast<std::int8_t>(integer(rng, 0, 3));
  m.queue_position = static_cast<std::int32_t>(integer(rng, 0, 10));
  m.detail = text(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::rtcm_t sample(Rng& rng) {
  aerie_msgs::rtcm_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.relay_seq = integer(rng, 1, 1000000);
  m.link = static_cast<std::int8_t>(integer(rng, 0, 1));
  m.length = static_cast<std::int32_t>(integer(rng, 6, 1029));
  for (int i = 0; i < m.length; ++i)
    m.frame.push_back(static_cast<std::uint8_t>(integer(rng, 0, 255)));
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::object_report_t sample(Rng& rng) {
  aerie_msgs::object_report_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.agent_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.event = static_cast<std::int8_t>(integer(rng, 0, 5));
  m.track_id = static_cast<std::int32_t>(integer(rng, 0, 100));
  m.color = sample<aerie_msgs::object_color_t>(rng);
  m.position = sample<aerie_msgs::vec3_t>(rng);
  m.position_variance = real(rng);
  m.confidence = real(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::sim_clock_t sample(Rng& rng) {
  aerie_msgs::sim_clock_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.sim_utime = integer(rng, 0, INT64_MAX / 2);
  m.rate = real(rng);
  m.paused = integer(rng, 0, 1) == 1;
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}
template <>
inline aerie_msgs::body_state_t sample(Rng& rng) {
  aerie_msgs::body_state_t m;
  m.id = static_cast<std::int32_t>(integer(rng, 0, 100));
  m.kind = static_cast<std::int8_t>(integer(rng, 0, 4));
  m.position = sample<aerie_msgs::vec3_t>(rng);
  fill(m.orientation, rng);
  m.velocity = sample<aerie_msgs::vec3_t>(rng);
  m.color = sample<aerie_msgs::object_color_t>(rng);
  m.carried_by = static_cast<std::int32_t>(integer(rng, 0, 3));
  return m;
}
template <>
inline aerie_msgs::sim_ground_truth_t sample(Rng& rng) {
  aerie_msgs::sim_ground_truth_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.start_utime = integer(rng, 0, INT64_MAX / 2);
  m.seed = integer(rng, 0, INT64_MAX / 2);
  m.num_bodies = static_cast<std::int32_t>(integer(rng, 0, 30));
  for (int i = 0; i < m.num_bodies; ++i) m.bodies.push_back(sample<aerie_msgs::body_state_t>(rng));
  return m;
}

template <>
inline aerie_msgs::sim_event_t sample(Rng& rng) {
  aerie_msgs::sim_event_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.t_s = real(rng);
  m.kind = sample<aerie_msgs::sim_event_kind_t>(rng);
  m.body = static_cast<std::int32_t>(integer(rng, 0, 16));
  m.other = static_cast<std::int32_t>(integer(rng, 0, 120));
  m.value = real(rng);
  m.detail = text(rng);
  m.kind_count = static_cast<std::int32_t>(integer(rng, 1, 1000));
  return m;
}

template <>
inline aerie_msgs::sim_imu_sample_t sample(Rng& rng) {
  aerie_msgs::sim_imu_sample_t m;
  m.utime = integer(rng, 0, INT64_MAX / 2);
  m.accel = sample<aerie_msgs::vec3_t>(rng);
  m.gyro = sample<aerie_msgs::vec3_t>(rng);
  return m;
}
template <>
inline aerie_msgs::sim_imu_t sample(Rng& rng) {
  aerie_msgs::sim_imu_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.num_samples = static_cast<std::int32_t>(integer(rng, 0, 10));
  for (int i = 0; i < m.num_samples; ++i)
    m.samples.push_back(sample<aerie_msgs::sim_imu_sample_t>(rng));
  return m;
}
template <>
inline aerie_msgs::sim_vio_t sample(Rng& rng) {
  aerie_msgs::sim_vio_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.position = sample<aerie_msgs::vec3_t>(rng);
  fill(m.orientation, rng);
  m.velocity = sample<aerie_msgs::vec3_t>(rng);
  fill(m.pose_covariance, rng);
  fill(m.velocity_covariance, rng);
  return m;
}
template <>
inline aerie_msgs::sim_gnss_t sample(Rng& rng) {
  aerie_msgs::sim_gnss_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.latitude = real(rng) / 20;
  m.longitude = real(rng) / 10;
  m.height = real(rng);
  m.fix = sample<aerie_msgs::rtk_fix_t>(rng);
  m.satellites = static_cast<std::int16_t>(integer(rng, 0, 40));
  fill(m.covariance, rng);
  return m;
}
template <>
inline aerie_msgs::sim_range_t sample(Rng& rng) {
  aerie_msgs::sim_range_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.range = real(rng);
  m.valid = integer(rng, 0, 1) == 1;
  return m;
}
template <>
inline aerie_msgs::sim_battery_t sample(Rng& rng) {
  aerie_msgs::sim_battery_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.voltage = real(rng);
  m.current = real(rng);
  return m;
}
template <>
inline aerie_msgs::sim_gripper_t sample(Rng& rng) {
  aerie_msgs::sim_gripper_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.magnet_on = integer(rng, 0, 1) == 1;
  m.contact = integer(rng, 0, 1) == 1;
  return m;
}
template <>
inline aerie_msgs::sim_autopilot_t sample(Rng& rng) {
  aerie_msgs::sim_autopilot_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.armed = integer(rng, 0, 1) == 1;
  m.can_arm = integer(rng, 0, 1) == 1;
  m.applied_seq = integer(rng, 0, 1000000);
  return m;
}
template <>
inline aerie_msgs::sim_actuator_t sample(Rng& rng) {
  aerie_msgs::sim_actuator_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.mav_id = static_cast<std::int32_t>(integer(rng, 1, 16));
  m.kind = static_cast<std::int8_t>(integer(rng, 0, 3));
  m.roll = real(rng);
  m.pitch = real(rng);
  m.yaw_absolute = integer(rng, 0, 1) == 1;
  m.yaw = real(rng);
  m.yaw_rate = real(rng);
  m.thrust = real(rng);
  m.on = integer(rng, 0, 1) == 1;
  m.rtcm_length = static_cast<std::int32_t>(integer(rng, 0, 1029));
  for (int i = 0; i < m.rtcm_length; ++i)
    m.rtcm.push_back(static_cast<std::uint8_t>(integer(rng, 0, 255)));
  return m;
}

template <>
inline aerie_msgs::rtcm_link_health_t sample(Rng& rng) {
  aerie_msgs::rtcm_link_health_t m;
  m.enabled = integer(rng, 0, 1) == 1;
  m.bytes_per_s = real(rng);
  m.frames_per_s = real(rng);
  m.last_frame_age = real(rng);
  m.bytes = integer(rng, 0, 1'000'000'000);
  m.frames = integer(rng, 0, 1'000'000);
  m.send_failures = integer(rng, 0, 1000);
  return m;
}
template <>
inline aerie_msgs::rtcm_relay_health_t sample(Rng& rng) {
  aerie_msgs::rtcm_relay_health_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.source_url = text(rng);
  m.source_state = static_cast<std::int8_t>(integer(rng, 0, 3));
  m.last_error = text(rng);
  m.bytes_per_s = real(rng);
  m.frames_per_s = real(rng);
  m.last_frame_age = real(rng);
  m.bytes = integer(rng, 0, 1'000'000'000);
  m.frames = integer(rng, 0, 1'000'000);
  m.crc_errors = integer(rng, 0, 1000);
  m.skipped_bytes = integer(rng, 0, 100000);
  m.reconnects = integer(rng, 0, 100);
  m.lcm = sample<aerie_msgs::rtcm_link_health_t>(rng);
  m.udp = sample<aerie_msgs::rtcm_link_health_t>(rng);
  m.last_relay_seq = integer(rng, 0, 1'000'000);
  return m;
}
template <>
inline aerie_msgs::operator_reply_t sample(Rng& rng) {
  aerie_msgs::operator_reply_t m;
  m.header = sample<aerie_msgs::header_t>(rng);
  m.operator_id = static_cast<std::int32_t>(integer(rng, 1000, 1002));
  m.request_id = integer(rng, 1, 1'000'000);
  m.accepted = integer(rng, 0, 1) == 1;
  m.command_id = integer(rng, 0, 1'000'000);
  m.reason = text(rng);
  m.signature = sample<aerie_msgs::signature_t>(rng);
  return m;
}

}  // namespace aerie::test
