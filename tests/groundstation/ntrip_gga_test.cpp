// The base position from the RTCM standard's own 1005 example and from a real 1006, and the GGA
// sentence built from it.
#include "groundstation/ntrip_gga.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::ntrip {
namespace {

using rtcm_test::frames_of;
using rtcm_test::read_capture;

TEST(NtripGga, StationPositionOfTheStandardsExample1005) {
  const auto frames = frames_of(read_capture("standard_examples.rtcm3"));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FALSE(station_position(frames[0]).has_value());  // 1029: no position
  const auto p = station_position(frames[1]);
  ASSERT_TRUE(p.has_value());
  // ECEF (1114104.5999, -4850729.7108, 3975521.4643) m, as the standard prints it.
  EXPECT_NEAR(p->latitude_deg, 38.8047594, 1e-6);
  EXPECT_NEAR(p->longitude_deg, -77.0647736, 1e-6);
  EXPECT_NEAR(p->height_m, 114.561, 1e-3);
}

TEST(NtripGga, StationPositionOfARealStreams1006) {
  int found = 0;
  for (const auto& f : frames_of(read_capture("bend_orgn.rtcm3"))) {
    if (rtcm3::message_type(f) != 1006) continue;
    const auto p = station_position(f);
    ASSERT_TRUE(p.has_value());
    EXPECT_NEAR(p->latitude_deg, 44.07, 0.05);  // Bend, Oregon
    EXPECT_NEAR(p->longitude_deg, -121.31, 0.05);
    ++found;
  }
  EXPECT_GT(found, 0);
}

TEST(NtripGga, SentenceFieldsAndChecksum) {
  const auto utc = std::chrono::system_clock::time_point(std::chrono::seconds(1700000000)) +
                   std::chrono::milliseconds(250);  // 2023-11-14 22:13:20.25 UTC
  const std::string s = gga_sentence({38.8047594, -77.0647736, 114.561}, utc);
  ASSERT_GE(s.size(), 6u);
  EXPECT_EQ(s.substr(s.size() - 2), "\r\n");
  const auto star = s.find('*');
  ASSERT_NE(star, std::string::npos);
  unsigned char sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(s[i]);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", sum);
  EXPECT_EQ(s.substr(star + 1, 2), hex);
  EXPECT_EQ(s.substr(0, star),
            "$GPGGA,221320.25,3848.28556,N,07703.88642,W,1,12,1.0,114.561,M,0.000,M,,");
  const std::string south = gga_sentence({-33.5, 151.25, -2}, utc);
  EXPECT_NE(south.find(",3330.00000,S,15115.00000,E,"), std::string::npos) << south;
}

}  // namespace
}  // namespace aerie::ntrip
