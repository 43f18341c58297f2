#include "agent/hal/sim/sim_link.hpp"

namespace aerie::hal::sim_link {
namespace {

aerie_msgs::vec3_t vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vec(const aerie_msgs::vec3_t& v) { return {v.x, v.y, v.z}; }

template <int N>
void put(const Eigen::Matrix<double, N, N>& m, double (&out)[N * N]) {
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) out[r * N + c] = m(r, c);
}
template <int N>
Eigen::Matrix<double, N, N> get(const double (&in)[N * N]) {
  Eigen::Matrix<double, N, N> m;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) m(r, c) = in[r * N + c];
  return m;
}

Time stamp(const aerie_msgs::header_t& h) { return from_utime(h.utime); }

}  // namespace

aerie_msgs::sim_imu_sample_t to_msg(const hal::ImuSample& s) {
  return {to_utime(s.stamp), vec(s.accel), vec(s.gyro)};
}
hal::ImuSample from_msg(const aerie_msgs::sim_imu_sample_t& m) {
  return {from_utime(m.utime), vec(m.accel), vec(m.gyro)};
}

aerie_msgs::sim_vio_t to_msg(const hal::VioOdometry& o, std::int32_t mav_id) {
  aerie_msgs::sim_vio_t m{};
  m.mav_id = mav_id;
  m.position = vec(o.position);
  m.orientation[0] = o.orientation.w();
  m.orientation[1] = o.orientation.x();
  m.orientation[2] = o.orientation.y();
  m.orientation[3] = o.orientation.z();
  m.velocity = vec(o.velocity);
  put<6>(o.pose_covariance, m.pose_covariance);
  put<3>(o.velocity_covariance, m.velocity_covariance);
  return m;
}
hal::VioOdometry from_msg(const aerie_msgs::sim_vio_t& m) {
  hal::VioOdometry o;
  o.stamp = stamp(m.header);
  o.position = vec(m.position);
  o.orientation =
      Eigen::Quaterniond(m.orientation[0], m.orientation[1], m.orientation[2], m.orientation[3]);
  o.velocity = vec(m.velocity);
  o.pose_covariance = get<6>(m.pose_covariance);
  o.velocity_covariance = get<3>(m.velocity_covariance);
  return o;
}

aerie_msgs::sim_gnss_t to_msg(const hal::GnssFix& g, std::int32_t mav_id) {
  aerie_msgs::sim_gnss_t m{};
  m.mav_id = mav_id;
  m.latitude = g.latitude_deg;
  m.longitude = g.longitude_deg;
  m.height = g.height_m;
  m.fix.value = static_cast<std::int8_t>(g.fix);
  m.satellites = static_cast<std::int16_t>(g.satellites);
  put<3>(g.covariance, m.covariance);
  return m;
}
hal::GnssFix from_msg(const aerie_msgs::sim_gnss_t& m) {
  hal::GnssFix g;
  g.stamp = stamp(m.header);
  g.latitude_deg = m.latitude;
  g.longitude_deg = m.longitude;
  g.height_m = m.height;
  g.fix = static_cast<hal::FixType>(m.fix.value);
  g.satellites = m.satellites;
  g.covariance = get<3>(m.covariance);
  return g;
}

aerie_msgs::sim_range_t to_msg(const hal::RangeSample& r, std::int32_t mav_id) {
  aerie_msgs::sim_range_t m{};
  m.mav_id = mav_id;
  m.range = r.range_m;
  m.valid = r.valid;
  return m;
}
hal::RangeSample from_msg(const aerie_msgs::sim_range_t& m) {
  return {stamp(m.header), m.range, m.valid != 0};
}

aerie_msgs::sim_battery_t to_msg(const hal::BatterySample& b, std::int32_t mav_id) {
  aerie_msgs::sim_battery_t m{};
  m.mav_id = mav_id;
  m.voltage = b.voltage_v;
  m.current = b.current_a;
  return m;
}
hal::BatterySample from_msg(const aerie_msgs::sim_battery_t& m) {
  return {stamp(m.header), m.voltage, m.current};
}

aerie_msgs::sim_gripper_t to_msg(const hal::GripperState& g, std::int32_t mav_id) {
  aerie_msgs::sim_gripper_t m{};
  m.mav_id = mav_id;
  m.magnet_on = g.magnet_on;
  m.contact = g.contact;
  return m;
}
hal::GripperState from_msg(const aerie_msgs::sim_gripper_t& m) {
  return {stamp(m.header), m.magnet_on != 0, m.contact != 0};
}

aerie_msgs::sim_actuator_t attitude_msg(const hal::AttitudeThrustCommand& c, std::int32_t mav_id) {
  aerie_msgs::sim_actuator_t m{};
  m.mav_id = mav_id;
  m.kind = aerie_msgs::sim_actuator_t::KIND_ATTITUDE;
  m.roll = c.roll_rad;
  m.pitch = c.pitch_rad;
  m.yaw_absolute = c.yaw_rad.has_value();
  m.yaw = c.yaw_rad.value_or(0.0);
  m.yaw_rate = c.yaw_rate_rad_s;
  m.thrust = c.thrust_mps2;
  return m;
}
hal::AttitudeThrustCommand attitude_from_msg(const aerie_msgs::sim_actuator_t& m) {
  hal::AttitudeThrustCommand c;
  c.roll_rad = m.roll;
  c.pitch_rad = m.pitch;
  if (m.yaw_absolute) c.yaw_rad = m.yaw;
  c.yaw_rate_rad_s = m.yaw_rate;
  c.thrust_mps2 = m.thrust;
  return c;
}

aerie_msgs::sim_actuator_t switch_msg(std::int8_t kind, bool on, std::int32_t mav_id) {
  aerie_msgs::sim_actuator_t m{};
  m.mav_id = mav_id;
  m.kind = kind;
  m.on = on;
  return m;
}

aerie_msgs::sim_actuator_t camera_done_msg(std::int32_t mav_id) {
  aerie_msgs::sim_actuator_t m{};
  m.mav_id = mav_id;
  m.kind = kKindCameraDone;
  return m;
}

aerie_msgs::sim_actuator_t rtcm_msg(std::span<const std::uint8_t> bytes, std::int32_t mav_id) {
  aerie_msgs::sim_actuator_t m{};
  m.mav_id = mav_id;
  m.kind = aerie_msgs::sim_actuator_t::KIND_RTCM;
  m.rtcm_length = static_cast<std::int32_t>(bytes.size());
  m.rtcm.assign(bytes.begin(), bytes.end());
  return m;
}

}  // namespace aerie::hal::sim_link
