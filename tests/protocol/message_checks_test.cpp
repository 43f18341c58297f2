// Content checks of received messages: valid messages pass, each kind of bad value is refused with
// the field named, and a typed subscription drops (and counts) what the checks refuse.
#include "protocol/message_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "tests/protocol/sample_messages.hpp"

namespace aerie {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

aerie_msgs::odometry_t odometry() {
  aerie_msgs::odometry_t o{};
  o.agent_id = 2;
  o.position = {12.5, -30, 5};
  o.orientation[0] = 1;
  o.velocity = {2, 0, 0};
  for (int i = 0; i < 6; ++i) o.pose_covariance[i * 7] = 0.01;
  return o;
}

aerie_msgs::polygon_t square(double half) {
  aerie_msgs::polygon_t p;
  p.num_points = 4;
  p.east = {-half, half, half, -half};
  p.north = {-half, -half, half, half};
  return p;
}

aerie_msgs::mission_t mission() {
  aerie_msgs::mission_t m{};
  m.agent_id = 1;
  m.mission_id = 7;
  m.arena.origin_latitude = 24.4672;
  m.arena.origin_longitude = 54.6031;
  m.arena.boundary.outer = square(45);
  m.num_regions = 1;
  m.regions.push_back(aerie_msgs::region_t{square(20), 0, {}});
  m.launch = {-41, -3, 0};
  m.altitude = 5;
  m.speed = 3;
  m.acceleration = 2;
  for (int i = 0; i < 3; ++i) {
    aerie_msgs::waypoint_t w{};
    w.position = {i * 8.0, 0, 5};
    w.yaw = kNaN;  // "keep current heading"
    m.waypoints.push_back(w);
  }
  m.num_waypoints = 3;
  m.start_index = 0;
  return m;
}

aerie_msgs::rtcm_t rtcm(int payload) {
  aerie_msgs::rtcm_t r{};
  r.relay_seq = 1;
  r.length = payload + 6;
  r.frame.assign(static_cast<std::size_t>(r.length), 0);
  r.frame[0] = 0xD3;
  r.frame[1] = static_cast<std::uint8_t>(payload >> 8);
  r.frame[2] = static_cast<std::uint8_t>(payload & 0xFF);
  return r;
}

TEST(MessageChecks, ValidMessagesPass) {
  EXPECT_EQ(check_message(odometry()), "");
  EXPECT_EQ(check_message(mission()), "");
  EXPECT_EQ(check_message(rtcm(0)), "");
  EXPECT_EQ(check_message(rtcm(1023)), "");
  aerie_msgs::agent_status_t s{};
  s.agent_id = 999;
  s.battery_voltage = 16.2;
  s.battery_remaining = 0.8;
  s.rtk_correction_age = -1;  // never received
  s.waypoint_count = 40;
  s.waypoint_index = 40;  // done
  EXPECT_EQ(check_message(s), "");
  aerie_msgs::command_t c{};
  c.target = aerie_msgs::command_t::FLEET;
  c.kind.value = aerie_msgs::command_kind_t::LAND;
  EXPECT_EQ(check_message(c), "");
  aerie_msgs::sim_range_t r{};
  r.mav_id = 1;
  r.range = kInf;  // meaningless when not valid
  r.valid = false;
  EXPECT_EQ(check_message(r), "");
}

TEST(MessageChecks, NonFiniteAndAbsurdPositionsAreRefused) {
  auto o = odometry();
  o.position.x = kNaN;
  EXPECT_EQ(check_message(o), "position.x = nan is not finite");
  o = odometry();
  o.position.y = 1e12;
  EXPECT_EQ(check_message(o), "position.y = 1e+12 is outside [-10000, 10000]");
  o = odometry();
  o.velocity.z = -kInf;
  EXPECT_EQ(check_message(o), "velocity.z = -inf is not finite");
  o = odometry();
  o.velocity = {300, 0, 0};
  EXPECT_EQ(check_message(o), "velocity has norm 300 above 100");
  o = odometry();
  o.orientation[0] = 0;  // not a rotation
  EXPECT_EQ(check_message(o), "orientation has norm 0, not 1");
  o = odometry();
  o.pose_covariance[14] = -1;
  EXPECT_EQ(check_message(o), "pose_covariance[14] = -1 is negative");
  o = odometry();
  o.twist_covariance[3] = kNaN;
  EXPECT_EQ(check_message(o), "twist_covariance[3] = nan is not finite");
}

TEST(MessageChecks, IdsOutsideTheAgentRangeAreRefused) {
  for (std::int32_t id : {0, -7, 1000, std::numeric_limits<std::int32_t>::max()}) {
    auto o = odometry();
    o.agent_id = id;
    EXPECT_EQ(check_message(o), "agent_id = " + std::to_string(id) + " is outside 1..999");
    aerie_msgs::dropbox_request_t q{};
    q.agent_id = id;
    EXPECT_NE(check_message(q), "") << id;
    aerie_msgs::command_t c{};
    c.target = id;
    EXPECT_NE(check_message(c), "") << id;
  }
}

TEST(MessageChecks, MissionsAreBoundedAndConsistent) {
  auto m = mission();
  m.start_index = 4;
  EXPECT_EQ(check_message(m), "start_index = 4 is outside 0..3");
  m = mission();
  m.num_waypoints = 4;  // one more than held
  EXPECT_EQ(check_message(m), "num_waypoints = 4 but 3 elements are held");
  m = mission();
  m.waypoints.resize(message_limits::kMaxWaypoints + 1);
  m.num_waypoints = static_cast<std::int32_t>(m.waypoints.size());
  EXPECT_EQ(check_message(m), "num_waypoints = 20001 is outside 0..20000");
  m = mission();
  m.waypoints[2].position.x = 1e12;
  EXPECT_EQ(check_message(m), "waypoints[2].position.x = 1e+12 is outside [-10000, 10000]");
  m = mission();
  m.waypoints[1].yaw = kInf;
  EXPECT_EQ(check_message(m), "waypoints[1].yaw = inf is not finite");
  m = mission();
  m.regions[0].outer.north[3] = kNaN;
  EXPECT_EQ(check_message(m), "regions[0].outer.north[3] = nan is not finite");
  m = mission();
  m.arena.boundary.outer.north.pop_back();
  EXPECT_EQ(check_message(m), "arena.boundary.outer.north holds 3 elements, east 4");
  m = mission();
  m.altitude = kNaN;
  EXPECT_EQ(check_message(m), "altitude = nan is not positive");
  m = mission();
  m.speed = -3;
  EXPECT_EQ(check_message(m), "speed = -3 is not positive");
  m = mission();
  m.arena.origin_latitude = 91;
  EXPECT_EQ(check_message(m), "arena.origin_latitude = 91 is outside [-90, 90]");
  m = mission();
  m.task = 2;
  EXPECT_EQ(check_message(m), "task = 2 is outside 0..1");
  m = mission();
  m.task = aerie_msgs::mission_t::TASK_LAND_ON_PLATFORM;
  m.track_centre[0] = 12.5;
  m.track_heading_deg = -30;
  EXPECT_EQ(check_message(m), "");
  m.track_centre[1] = kNaN;
  EXPECT_EQ(check_message(m), "track_centre[1] = nan is not finite");
  m.track_centre[1] = 0;
  m.track_heading_deg = 400;
  EXPECT_EQ(check_message(m), "track_heading_deg = 400 is outside [-360, 360]");
}

TEST(MessageChecks, EnumsHoldOneOfTheirConstants) {
  aerie_msgs::agent_status_t s{};
  s.agent_id = 1;
  s.mission_state.value = 13;
  EXPECT_EQ(check_message(s), "mission_state = 13 is outside 0..12");
  aerie_msgs::heartbeat_t h{};
  h.role = -1;
  EXPECT_EQ(check_message(h), "role = -1 is outside 0..3");
  h.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
  h.uptime = kNaN;
  EXPECT_EQ(check_message(h), "uptime = nan is not finite");
  aerie_msgs::command_t c{};
  c.target = 1;
  c.kind.value = 9;
  EXPECT_EQ(check_message(c), "kind = 9 is outside 0..5");
}

TEST(MessageChecks, RtcmIsOneWholeFrame) {
  auto r = rtcm(10);
  r.frame[0] = 0x00;
  EXPECT_EQ(check_message(r), "frame starts with 0x00, not the RTCM 3 preamble 0xD3");
  r = rtcm(10);
  r.frame[2] = 11;
  EXPECT_EQ(check_message(r), "frame declares 11 payload bytes, 10 are held");
  r = rtcm(10);
  r.relay_seq = 0;
  EXPECT_EQ(check_message(r), "relay_seq = 0 is outside 1..9223372036854775807");
  r = rtcm(0);
  r.length = 5;
  r.frame.resize(5);
  EXPECT_EQ(check_message(r), "length = 5 is outside 6..1029");
}

TEST(MessageChecks, SimulatorStreamsAreChecked) {
  aerie_msgs::sim_imu_t imu{};
  imu.mav_id = 1;
  imu.samples.resize(2);
  imu.num_samples = 2;
  imu.samples[1].accel = {0, 0, kNaN};
  EXPECT_EQ(check_message(imu), "samples[1].accel.z = nan is not finite");
  aerie_msgs::sim_clock_t clock{};
  clock.sim_utime = -5;
  EXPECT_EQ(check_message(clock), "sim_utime = -5 is outside 0..9223372036854775807");
  clock.sim_utime = 5;
  clock.rate = kNaN;
  EXPECT_EQ(check_message(clock), "rate = nan is not finite");
  aerie_msgs::sim_gnss_t g{};
  g.mav_id = 1;
  g.fix.value = aerie_msgs::rtk_fix_t::FIXED;
  g.latitude = kNaN;
  EXPECT_EQ(check_message(g), "latitude = nan is not finite");
  g.fix.value = aerie_msgs::rtk_fix_t::NONE;  // the position is meaningless without a fix
  EXPECT_EQ(check_message(g), "");
}

// Every type's check runs on arbitrary samples without throwing: it passes or names a field.
template <class T>
void check_samples() {
  test::Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const T m = test::sample<T>(rng);
    std::string problem;
    EXPECT_NO_THROW(problem = check_message(m)) << T::getTypeName();
    if (!problem.empty()) EXPECT_NE(problem.find(' '), std::string::npos) << problem;
  }
}

TEST(MessageChecks, ArbitrarySamplesNeverThrow) {
  check_samples<aerie_msgs::ack_t>();
  check_samples<aerie_msgs::agent_status_t>();
  check_samples<aerie_msgs::command_t>();
  check_samples<aerie_msgs::dropbox_deny_t>();
  check_samples<aerie_msgs::dropbox_grant_t>();
  check_samples<aerie_msgs::dropbox_release_t>();
  check_samples<aerie_msgs::dropbox_request_t>();
  check_samples<aerie_msgs::heartbeat_t>();
  check_samples<aerie_msgs::mission_t>();
  check_samples<aerie_msgs::object_report_t>();
  check_samples<aerie_msgs::odometry_t>();
  check_samples<aerie_msgs::operator_reply_t>();
  check_samples<aerie_msgs::rtcm_relay_health_t>();
  check_samples<aerie_msgs::rtcm_t>();
  check_samples<aerie_msgs::sim_actuator_t>();
  check_samples<aerie_msgs::sim_autopilot_t>();
  check_samples<aerie_msgs::sim_battery_t>();
  check_samples<aerie_msgs::sim_clock_t>();
  check_samples<aerie_msgs::sim_event_t>();
  check_samples<aerie_msgs::sim_gnss_t>();
  check_samples<aerie_msgs::sim_gripper_t>();
  check_samples<aerie_msgs::sim_ground_truth_t>();
  check_samples<aerie_msgs::sim_imu_t>();
  check_samples<aerie_msgs::sim_range_t>();
  check_samples<aerie_msgs::sim_vio_t>();
}

TEST(MessageChecks, SubscriptionsDropAndCountInvalidMessages) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  DropCounter drops;
  std::vector<double> got;
  auto sub = subscribe<aerie_msgs::odometry_t>(
      bus, "ODOM",
      [&](const aerie_msgs::odometry_t& o, std::string_view) { got.push_back(o.position.x); },
      &drops);
  Publisher<aerie_msgs::odometry_t> pub(bus, ex, "ODOM", 2);
  auto o = odometry();
  for (double x : {1.0, kNaN, 1e12, 2.0, -kInf}) {
    o.position.x = x;
    pub.publish(o);
  }
  ex.run();
  EXPECT_EQ(got, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(drops.invalid, 3u);
  EXPECT_EQ(drops.undecodable, 0u);
}

}  // namespace
}  // namespace aerie
