// The relay reading a udp:// source: several frames per datagram and frames split across two.
#include "groundstation/rtcm_udp_transport.hpp"

#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

TEST_F(RtcmRelayTest, UdpSourceDatagramsAreFramed) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  RtcmRelay relay(bus, ex, relay_signer(), options_for("udp://127.0.0.1:0", rx));
  ASSERT_NE(relay.udp_port(), 0);
  asio::ip::udp::socket tx(ex.io_context(), asio::ip::udp::endpoint(asio::ip::udp::v4(), 0));
  const asio::ip::udp::endpoint to(asio::ip::make_address("127.0.0.1"), relay.udp_port());
  // Several frames per datagram, and a frame split across two datagrams.
  const Bytes all = concat(frames);
  std::size_t i = 0;
  asio::steady_timer timer(ex.io_context());
  std::function<void()> next = [&] {
    if (i >= all.size()) return;
    const std::size_t n = std::min<std::size_t>(700, all.size() - i);
    tx.send_to(asio::buffer(all.data() + i, n), to);
    i += n;
    timer.expires_after(1ms);
    timer.async_wait([&](auto) { next(); });
  };
  next();
  ASSERT_TRUE(run_until(
      ex, [&] { return got(frames.size()); }, 10s));
  expect_both_links(rx, frames);
}

}  // namespace
}  // namespace aerie::rtcm_test
