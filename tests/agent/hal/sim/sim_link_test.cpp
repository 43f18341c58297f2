// The wire form of the simulated HAL: every sample and command read back equals what was sent,
// through the encoded bytes, except stamps, which travel in whole microseconds.
#include "agent/hal/sim/sim_link.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include "protocol/codec.hpp"

namespace aerie::hal::sim_link {
namespace {

using namespace std::chrono_literals;

// Through encode and decode, as on the bus; the header's stamp is set as a Publisher would.
template <class Msg>
Msg over_the_wire(Msg m, Time stamp = Time{}) {
  m.header.utime = to_utime(stamp);
  auto back = decode<Msg>(encode(m));
  EXPECT_TRUE(back.ok());
  return back ? *back : Msg{};
}

TEST(SimLink, ImuSamplesKeepEveryValueAndTheirOwnStamp) {
  const ImuSample s{Time{1'234'567us}, {0.1, -0.2, 9.81}, {1e-3, -2e-3, 3e-3}};
  const ImuSample back = from_msg(to_msg(s));
  EXPECT_EQ(back.stamp, s.stamp);
  EXPECT_EQ(back.accel, s.accel);
  EXPECT_EQ(back.gyro, s.gyro);
}

TEST(SimLink, VioKeepsPoseVelocityAndRowMajorCovariances) {
  VioOdometry o;
  o.position = {1.5, -2.25, 3.125};
  o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  o.velocity = {0.5, 0.25, -0.125};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) o.pose_covariance(r, c) = r * 10 + c;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.velocity_covariance(r, c) = 100 + r * 10 + c;
  // A 30 Hz stamp off the microsecond grid arrives truncated, less than 1 us early.
  o.stamp = Time{33'333'333ns};
  const aerie_msgs::sim_vio_t m = over_the_wire(to_msg(o, 2), o.stamp);
  EXPECT_EQ(m.mav_id, 2);
  EXPECT_EQ(m.pose_covariance[1], 1.0);   // row 0, column 1
  EXPECT_EQ(m.pose_covariance[6], 10.0);  // row 1, column 0
  const VioOdometry back = from_msg(m);
  EXPECT_EQ(back.stamp, Time{33'333us});
  EXPECT_EQ(back.position, o.position);
  EXPECT_EQ(back.orientation.coeffs(), o.orientation.coeffs());
  EXPECT_EQ(back.velocity, o.velocity);
  EXPECT_EQ(back.pose_covariance, o.pose_covariance);
  EXPECT_EQ(back.velocity_covariance, o.velocity_covariance);
}

TEST(SimLink, GnssRangeBatteryAndGripperRoundTrip) {
  GnssFix g;
  g.latitude_deg = 24.4672123456789;
  g.longitude_deg = 54.6031987654321;
  g.height_m = 5.25;
  g.fix = FixType::kFloat;
  g.satellites = 17;
  g.covariance = Eigen::Matrix3d::Identity() * 0.04;
  g.covariance(0, 2) = 0.01;
  const Time t{2s};
  const GnssFix gb = from_msg(over_the_wire(to_msg(g, 1), t));
  EXPECT_EQ(gb.stamp, t);
  EXPECT_EQ(gb.latitude_deg, g.latitude_deg);
  EXPECT_EQ(gb.longitude_deg, g.longitude_deg);
  EXPECT_EQ(gb.height_m, g.height_m);
  EXPECT_EQ(gb.fix, FixType::kFloat);
  EXPECT_EQ(gb.satellites, 17);
  EXPECT_EQ(gb.covariance, g.covariance);

  const RangeSample rb = from_msg(over_the_wire(to_msg(RangeSample{t, 4.75, true}, 1), t));
  EXPECT_EQ(rb.stamp, t);
  EXPECT_EQ(rb.range_m, 4.75);
  EXPECT_TRUE(rb.valid);

  const BatterySample bb = from_msg(over_the_wire(to_msg(BatterySample{t, 24.3, 31.5}, 1), t));
  EXPECT_EQ(bb.voltage_v, 24.3);
  EXPECT_EQ(bb.current_a, 31.5);

  const GripperState pb = from_msg(over_the_wire(to_msg(GripperState{t, true, false}, 1), t));
  EXPECT_TRUE(pb.magnet_on);
  EXPECT_FALSE(pb.contact);
}

TEST(SimLink, AttitudeCommandsKeepAnAbsoluteYawOrARate) {
  AttitudeThrustCommand heading;
  heading.roll_rad = 0.1;
  heading.pitch_rad = -0.2;
  heading.yaw_rad = 1.25;
  heading.thrust_mps2 = 9.9;
  const aerie_msgs::sim_actuator_t m = over_the_wire(attitude_msg(heading, 3));
  EXPECT_EQ(m.kind, aerie_msgs::sim_actuator_t::KIND_ATTITUDE);
  EXPECT_EQ(m.mav_id, 3);
  const AttitudeThrustCommand back = attitude_from_msg(m);
  EXPECT_EQ(back.roll_rad, 0.1);
  EXPECT_EQ(back.pitch_rad, -0.2);
  ASSERT_TRUE(back.yaw_rad.has_value());
  EXPECT_EQ(*back.yaw_rad, 1.25);
  EXPECT_EQ(back.thrust_mps2, 9.9);

  AttitudeThrustCommand rate;
  rate.yaw_rate_rad_s = -0.5;
  const AttitudeThrustCommand rate_back = attitude_from_msg(over_the_wire(attitude_msg(rate, 3)));
  EXPECT_FALSE(rate_back.yaw_rad.has_value());
  EXPECT_EQ(rate_back.yaw_rate_rad_s, -0.5);
}

TEST(SimLink, SwitchesAndRtcmBytes) {
  const auto arm = over_the_wire(switch_msg(aerie_msgs::sim_actuator_t::KIND_ARM, true, 1));
  EXPECT_EQ(arm.kind, aerie_msgs::sim_actuator_t::KIND_ARM);
  EXPECT_TRUE(arm.on);
  const std::vector<std::uint8_t> bytes = {0xD3, 0x00, 0x13, 0x3E, 0xD0};
  const auto rtcm = over_the_wire(rtcm_msg(bytes, 1));
  EXPECT_EQ(rtcm.kind, aerie_msgs::sim_actuator_t::KIND_RTCM);
  EXPECT_EQ(rtcm.rtcm, bytes);
}

}  // namespace
}  // namespace aerie::hal::sim_link
