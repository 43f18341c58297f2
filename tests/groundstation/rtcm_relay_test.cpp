// The real-time relay as a whole: both links to the agents (deduplicated), the UDP broadcast on
// the subnet, the stall watchdog and reconnection with backoff, and configuration refused at
// construction. Each transport's own tests: rtcm_{tcp,udp,serial,file}_transport_test.cpp.
#include "groundstation/rtcm_relay.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <filesystem>

#include "aerie_msgs/header_t.hpp"
#include "protocol/rtcm_dedup.hpp"
#include "protocol/simulation_keys.hpp"
#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

TEST_F(RtcmRelayTest, AgentsPassEachFrameOnceFromBothLinks) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  TcpFeeder server(ex.io_context(), {stream}, true, 12);
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(100); }, 20s));
  RtcmDedup dedup;
  std::vector<Bytes> passed;
  // Interleave the links as an agent would hear them.
  for (std::size_t i = 0; i < rx.lcm.size(); ++i) {
    for (const auto* m : {i % 2 ? &rx.udp[i] : &rx.lcm[i], i % 2 ? &rx.lcm[i] : &rx.udp[i]}) {
      if (dedup.accept(*m)) passed.emplace_back(m->frame.begin(), m->frame.end());
    }
  }
  EXPECT_EQ(passed, frames_of(stream));
  EXPECT_EQ(dedup.stats().duplicates, 100u);
}

TEST_F(RtcmRelayTest, UdpBroadcastReachesAListenerOnTheSubnet) {
  if (!test::broadcast_skip_reason().empty()) GTEST_SKIP() << test::broadcast_skip_reason();
  ASSERT_EQ(test::udp_link_address(), "127.255.255.255");
  // A second, independent listener on the same port (as a second agent on the subnet).
  asio::ip::udp::socket other(ex.io_context());
  other.open(asio::ip::udp::v4());
  other.set_option(asio::socket_base::reuse_address(true));
  const Bytes stream = read_capture("standard_examples.rtcm3");
  RtcmRelayOptions o = options_for("file://" + capture_path("standard_examples.rtcm3"), rx);
  o.udp_port = 0;
  // Bind both listeners to one fresh port with SO_REUSEADDR: both get every broadcast.
  asio::ip::udp::socket first(ex.io_context());
  first.open(asio::ip::udp::v4());
  first.set_option(asio::socket_base::reuse_address(true));
  first.bind(asio::ip::udp::endpoint(asio::ip::address_v4::any(), 0));
  o.udp_port = first.local_endpoint().port();
  other.bind(asio::ip::udp::endpoint(asio::ip::address_v4::any(), o.udp_port));
  int first_got = 0;
  int other_got = 0;
  std::array<std::uint8_t, 4096> b1{}, b2{};
  std::function<void()> r1 = [&] {
    first.async_receive(asio::buffer(b1), [&](auto ec, std::size_t) {
      if (!ec) ++first_got, r1();
    });
  };
  std::function<void()> r2 = [&] {
    other.async_receive(asio::buffer(b2), [&](auto ec, std::size_t) {
      if (!ec) ++other_got, r2();
    });
  };
  r1();
  r2();
  RtcmRelay relay(bus, ex, relay_signer(), o);
  EXPECT_TRUE(run_until(
      ex, [&] { return first_got == 2 && other_got == 2; }, 5s))
      << first_got << " " << other_got;
}

TEST_F(RtcmRelayTest, StalledSourceIsClosedAndReconnected) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  const std::vector<Bytes> first(frames.begin(), frames.begin() + 40);
  const std::vector<Bytes> rest(frames.begin() + 40, frames.end());
  // First connection: 40 frames, then silence with the socket open. Second: the rest.
  TcpFeeder server(ex.io_context(), {concat(first), concat(rest)}, true, 5);
  RtcmRelayOptions o = options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx);
  o.stall_timeout = 300ms;
  RtcmRelay relay(bus, ex, relay_signer(), o);
  ASSERT_TRUE(run_until(
      ex, [&] { return got(40); }, 20s));
  EXPECT_EQ(relay.health().source.reconnects, 0u);
  ASSERT_TRUE(run_until(
      ex, [&] { return got(frames.size()); }, 20s));
  expect_both_links(rx, frames);
  const auto h = relay.health();
  EXPECT_EQ(h.source.reconnects, 1u);
  EXPECT_EQ(server.accepted(), 2);
  EXPECT_NE(h.source.last_error.find("no data"), std::string::npos) << h.source.last_error;
}

TEST_F(RtcmRelayTest, RefusedAndClosedConnectionsAreRetriedWithBackoff) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  // Find a port nobody listens on, then start the server there only after a while.
  std::uint16_t port = 0;
  {
    asio::ip::tcp::acceptor probe(ex.io_context(),
                                  asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
    port = probe.local_endpoint().port();
  }
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("tcp://127.0.0.1:" + std::to_string(port), rx));
  run_until(
      ex, [] { return false; }, 300ms);
  auto h = relay.health();
  EXPECT_GE(h.source.reconnects, 2u);  // 50 ms, 100 ms, 200 ms...
  EXPECT_LE(h.source.reconnects, 4u);
  EXPECT_NE(h.source.last_error.find("refused"), std::string::npos) << h.source.last_error;
  EXPECT_EQ(h.source.state, RtcmSourceState::kWaitingToReconnect);
  // The server closes after each half: the relay reconnects and loses nothing.
  const std::vector<Bytes> a(frames.begin(), frames.begin() + 50);
  const std::vector<Bytes> b(frames.begin() + 50, frames.end());
  TcpFeeder server(ex.io_context(), {concat(a), concat(b)}, false, 6, port);
  ASSERT_TRUE(run_until(
      ex, [&] { return got(frames.size()); }, 20s));
  expect_both_links(rx, frames);
  EXPECT_EQ(relay.health().source.last_error, "closed by the other end");
}

TEST(RtcmRelayConfig, BadSourcesAndLinkAddressesAreRefusedWithAClearError) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  RealtimeExecutor ex;
  InProcessBus bus(ex);
  const Signer signer(aerie_msgs::header_t::GROUND_STATION,
                      simulation_key(aerie_msgs::header_t::GROUND_STATION));
  RtcmRelayOptions o;
  o.source = RtcmSource::parse("file:///no/such/capture.rtcm3");
  o.udp_address = "127.0.0.1";
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, signer, o); }).find("/no/such/capture.rtcm3"),
            std::string::npos);
  o.source = RtcmSource::parse("serial:///dev/no-such-tty");
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, signer, o); }).find("/dev/no-such-tty"),
            std::string::npos);
  {
    // A writable regular file is no terminal.
    char not_a_tty[] = "/tmp/aerie-not-a-tty-XXXXXX";
    const int fd = mkstemp(not_a_tty);
    ASSERT_GE(fd, 0);
    ::close(fd);
    o.source = RtcmSource::parse(std::string("serial://") + not_a_tty);
    EXPECT_NE(message([&] { RtcmRelay r(bus, ex, signer, o); }).find("is not a serial device"),
              std::string::npos);
    std::filesystem::remove(not_a_tty);
  }
  o.source = RtcmSource::parse("file://" + capture_path("standard_examples.rtcm3"));
  o.udp_address = "192.168.1.256";
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, signer, o); }).find("192.168.1.256"),
            std::string::npos);
  o.udp_address = "127.0.0.1";
  o.source = RtcmSource::parse("udp://127.0.0.1:0");
  o.source.address = "not-an-ip";
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, signer, o); }).find("not-an-ip"), std::string::npos);
}

}  // namespace
}  // namespace aerie::rtcm_test
