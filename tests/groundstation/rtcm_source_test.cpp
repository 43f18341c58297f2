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

}  // namespace
}  // namespace aerie
