// The relay reading a serial:// source: a pseudo-terminal in raw mode.
#include "groundstation/rtcm_serial_transport.hpp"

#include <fcntl.h>
#include <stdlib.h>

#include <boost/asio/posix/stream_descriptor.hpp>

#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

TEST_F(RtcmRelayTest, SerialDeviceIsReadInRawMode) {
  // A pseudo-terminal stands in for the receiver's serial port: the relay opens the slave path
  // and sets raw mode; the test writes the capture into the master side.
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);
  asio::posix::stream_descriptor m(ex.io_context(), master);
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  RtcmRelay relay(bus, ex, relay_signer(), options_for("serial://" + slave + "?baud=115200", rx));
  std::size_t i = 0;
  asio::steady_timer timer(ex.io_context());
  std::function<void()> next = [&] {
    if (i >= stream.size()) return;
    const std::size_t n = std::min<std::size_t>(256, stream.size() - i);
    asio::write(m, asio::buffer(stream.data() + i, n));
    i += n;
    timer.expires_after(1ms);
    timer.async_wait([&](auto) { next(); });
  };
  next();
  ASSERT_TRUE(run_until(
      ex, [&] { return got(100); }, 10s));
  // Raw mode: bytes such as 0x0a, 0x0d, 0x11 and 0x7f went through unchanged.
  expect_both_links(rx, frames_of(stream));
}

}  // namespace
}  // namespace aerie::rtcm_test
