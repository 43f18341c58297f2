// The on-board end of the second correction link, on loopback with a real UDP socket.
#include "agent/fleet/rtcm_udp_link.hpp"

#include <gtest/gtest.h>

#include <boost/asio/ip/udp.hpp>
#include <vector>

#include "protocol/codec.hpp"
#include "protocol/constants.hpp"
#include "protocol/realtime_executor.hpp"

namespace aerie::fleet {
namespace {

using namespace std::chrono_literals;
namespace asio = boost::asio;

TEST(RtcmUdpLink, PassesDecodedDatagramsAndCountsGarbage) {
  RealtimeExecutor ex;
  std::vector<aerie_msgs::rtcm_t> got;
  RtcmUdpLink link(ex.io_context(), "127.0.0.1", 0,
                   [&](const aerie_msgs::rtcm_t& m) { got.push_back(m); });
  ASSERT_NE(link.port(), 0);
  asio::ip::udp::socket tx(ex.io_context(), asio::ip::udp::v4());
  const asio::ip::udp::endpoint to(asio::ip::make_address_v4("127.0.0.1"), link.port());
  for (int i = 1; i <= 20; ++i) {
    aerie_msgs::rtcm_t m{};
    m.relay_seq = i;
    m.link = aerie_msgs::rtcm_t::LINK_UDP_BROADCAST;
    // One whole RTCM 3 frame: preamble, a 1-byte payload, three (unchecked) CRC bytes.
    m.frame = {0xD3, 0x00, 0x01, 0x42, 0x00, 0x00, static_cast<std::uint8_t>(i)};
    m.length = 7;
    const std::vector<std::uint8_t> bytes = encode(m);
    tx.send_to(asio::buffer(bytes), to);
    if (i % 5 == 0) {
      const std::vector<std::uint8_t> garbage(37, static_cast<std::uint8_t>(i));
      tx.send_to(asio::buffer(garbage), to);
    }
  }
  for (int tries = 0; tries < 100 && link.stats().datagrams < 24; ++tries) ex.run_for(20ms);
  EXPECT_EQ(link.stats().datagrams, 24u);
  EXPECT_EQ(link.stats().undecodable, 4u);
  ASSERT_EQ(got.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(got[static_cast<std::size_t>(i)].relay_seq, i + 1);
    EXPECT_EQ(got[static_cast<std::size_t>(i)].frame.back(), i + 1);
  }
}

TEST(RtcmUdpLink, RefusesABadAddressWithItsName) {
  RealtimeExecutor ex;
  try {
    RtcmUdpLink link(ex.io_context(), "broadcast.local", kRtcmUdpPort, {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'broadcast.local' is not an IPv4 address"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace aerie::fleet
