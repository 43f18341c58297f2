// Parsing of the relay's source URLs: what is refused (naming the culprit) and what each URL
// becomes.
#include "groundstation/rtcm_source.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace aerie {
namespace {

TEST(RtcmSource, BadUrlsAreRefusedWithAClearError) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { RtcmSource::parse("tcp://base.local:2101"); }).find("base.local"),
            std::string::npos);
  EXPECT_NE(message([] { RtcmSource::parse("tcp://127.0.0.1"); }).find("PORT"), std::string::npos);
  EXPECT_NE(message([] { RtcmSource::parse("tcp://127.0.0.1:99999"); }).find("99999"),
            std::string::npos);
  EXPECT_NE(message([] { RtcmSource::parse("ntrip://x:1"); }).find("ntrip"), std::string::npos);
  EXPECT_NE(message([] { RtcmSource::parse("serial:///dev/ttyS0?baud=12345"); }).find("12345"),
            std::string::npos);
  EXPECT_NE(message([] { RtcmSource::parse("file://x?speed=2"); }).find("speed"),
            std::string::npos);
  EXPECT_THROW(RtcmSource::parse("file://x?rate=-1"), std::invalid_argument);

  EXPECT_EQ(RtcmSource::parse("udp://:2101").url(), "udp://0.0.0.0:2101");
  EXPECT_EQ(RtcmSource::parse("tcp://[::1]:2101").url(), "tcp://[::1]:2101");
  EXPECT_EQ(RtcmSource::parse("serial:///dev/ttyUSB0").baud, 115200);
  const RtcmSource f = RtcmSource::parse("file://a.rtcm3?rate=1000&loop=1");
  EXPECT_EQ(f.rate_bytes_per_s, 1000);
  EXPECT_TRUE(f.loop);
}

TEST(RtcmSource, NtripUrls) {
  const auto message = [](const std::string& url) {
    try {
      RtcmSource::parse(url);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const RtcmSource n = RtcmSource::parse("ntrip://me:p%40ss%3Aw@caster.example:2101/MOUNT1");
  EXPECT_EQ(n.kind, RtcmSource::Kind::kNtrip);
  EXPECT_EQ(n.user, "me");
  EXPECT_EQ(n.password, "p@ss:w");
  EXPECT_EQ(n.address, "caster.example");
  EXPECT_EQ(n.port, 2101);
  EXPECT_EQ(n.mount, "MOUNT1");
  EXPECT_EQ(n.ntrip_version, 2);
  EXPECT_FALSE(n.gga_position);
  EXPECT_EQ(n.url(), "ntrip://me:***@caster.example:2101/MOUNT1");  // never the password
  const RtcmSource v = RtcmSource::parse("ntrip://10.0.0.2:2101/VRS?version=1&gga=-33.5,151.25,40");
  EXPECT_EQ(v.ntrip_version, 1);
  ASSERT_TRUE(v.gga_position);
  EXPECT_DOUBLE_EQ(v.gga_position->latitude_deg, -33.5);
  EXPECT_DOUBLE_EQ(v.gga_position->longitude_deg, 151.25);
  EXPECT_DOUBLE_EQ(v.gga_position->height_m, 40);
  EXPECT_EQ(v.url(), "ntrip://10.0.0.2:2101/VRS?version=1");

  EXPECT_EQ(message("ntrip://caster:2101"),
            "rtcm source 'ntrip://caster:2101': no mount point (ntrip://HOST:PORT/MOUNT; aerie rtk "
            "sourcetable ntrip://HOST:PORT lists them)");
  EXPECT_EQ(message("ntrip://me:secret@caster/M"),
            "rtcm source 'ntrip://me:***@caster/M': missing ':PORT'");  // never the password
  EXPECT_NE(message("ntrip://caster:0/M").find("port other than 0"), std::string::npos);
  EXPECT_NE(message("ntrip://caster:2101/M?version=3").find("version='3' is not 1 or 2"),
            std::string::npos);
  EXPECT_NE(message("ntrip://caster:2101/M?gga=1,2").find("gga='1,2' is not LAT,LON,HEIGHT"),
            std::string::npos);
  EXPECT_NE(message("ntrip://caster:2101/M?gga=91,2,3").find("out of range"), std::string::npos);
  EXPECT_NE(message("ntrip://u:%zz@caster:2101/M").find("two hex digits"), std::string::npos);
  EXPECT_NE(message("ntrip://caster:2101/a/b").find("no '/'"), std::string::npos);
  EXPECT_NE(message("ntrip://caster:2101/M?user=x").find("unknown option 'user'"),
            std::string::npos);
}

}  // namespace
}  // namespace aerie
