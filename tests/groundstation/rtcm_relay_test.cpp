#include "groundstation/rtcm_relay.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/rtcm3.hpp"
#include "protocol/rtcm_dedup.hpp"
#include "tests/groundstation/netns.hpp"
#include "tests/protocol/udpm_env.hpp"

namespace aerie {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

std::string capture_path(const std::string& name) {
  return std::string(AERIE_SOURCE_DIR) + "/tests/data/rtcm/" + name;
}

Bytes read_capture(const std::string& name) {
  std::ifstream in(capture_path(name), std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + capture_path(name));
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

std::vector<Bytes> frames_of(const Bytes& stream) {
  std::vector<Bytes> out;
  rtcm3::Framer f;
  const auto keep = [&](std::span<const std::uint8_t> s) { out.emplace_back(s.begin(), s.end()); };
  f.feed(stream, keep);
  f.finish(keep);
  return out;
}

Bytes concat(const std::vector<Bytes>& parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Runs the executor until `done` holds (checked every 2 ms) or `timeout` passes.
bool run_until(RealtimeExecutor& ex, const std::function<bool()>& done, Duration timeout) {
  auto check = ex.every(2ms, [&] {
    if (done()) ex.stop();
  });
  ex.run_for(timeout);
  return done();
}

// A TCP server on 127.0.0.1 (any port) standing in for the base receiver. Connection i gets
// scripts[i] in seeded random chunks, one chunk per `interval`; afterwards the server closes
// that connection, or keeps it open and silent when `hold` is set. Connections beyond the
// scripts are accepted and held silent.
class TcpFeeder {
 public:
  TcpFeeder(asio::io_context& io, std::vector<Bytes> scripts, bool hold, std::uint32_t seed,
            std::uint16_t port = 0)
      : io_(io),
        acceptor_(io, asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port)),
        scripts_(std::move(scripts)),
        hold_(hold),
        rng_(seed) {
    accept();
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  int accepted() const { return accepted_; }
  // Starts sending only when allowed (for pipelines whose far end must connect first).
  std::function<bool()> gate = [] { return true; };
  std::size_t max_chunk = 600;
  Duration interval = 1ms;

 private:
  struct Conn {
    explicit Conn(asio::io_context& io) : socket(io), timer(io) {}
    asio::ip::tcp::socket socket;
    asio::steady_timer timer;
    Bytes data;
    std::size_t sent = 0;
  };

  void accept() {
    acceptor_.async_accept([this](const boost::system::error_code& ec, asio::ip::tcp::socket s) {
      if (ec) return;
      auto c = std::make_shared<Conn>(io_);
      c->socket = std::move(s);
      if (static_cast<std::size_t>(accepted_) < scripts_.size()) c->data = scripts_[accepted_];
      ++accepted_;
      conns_.push_back(c);
      send(c);
      accept();
    });
  }

  void send(const std::shared_ptr<Conn>& c) {
    c->timer.expires_after(interval);
    c->timer.async_wait([this, c](const boost::system::error_code& ec) {
      if (ec) return;
      if (!gate()) {
        send(c);
        return;
      }
      if (c->sent >= c->data.size()) {
        if (!hold_) c->socket.close();
        return;
      }
      std::uniform_int_distribution<std::size_t> size(1, max_chunk);
      const std::size_t n = std::min(size(rng_), c->data.size() - c->sent);
      boost::system::error_code wec;
      asio::write(c->socket, asio::buffer(c->data.data() + c->sent, n), wec);
      if (wec) return;
      c->sent += n;
      send(c);
    });
  }

  asio::io_context& io_;
  asio::ip::tcp::acceptor acceptor_;
  std::vector<Bytes> scripts_;
  bool hold_;
  std::mt19937 rng_;
  int accepted_ = 0;
  std::vector<std::shared_ptr<Conn>> conns_;
};

// What the agents see: rtcm_t from the bus and from the UDP link, decoded.
class Receiver {
 public:
  Receiver(Bus& bus, asio::io_context& io)
      : udp_(io, asio::ip::udp::endpoint(asio::ip::address_v4::any(), 0)) {
    sub_ = subscribe<aerie_msgs::rtcm_t>(
        bus, std::string(channels::kRtcm),
        [this](const aerie_msgs::rtcm_t& m, std::string_view) { lcm.push_back(m); });
    receive();
  }
  std::uint16_t udp_port() const { return udp_.local_endpoint().port(); }

  std::vector<aerie_msgs::rtcm_t> lcm;
  std::vector<aerie_msgs::rtcm_t> udp;
  int undecodable = 0;

 private:
  void receive() {
    udp_.async_receive(asio::buffer(buf_),
                       [this](const boost::system::error_code& ec, std::size_t n) {
                         if (ec) return;
                         auto m = decode<aerie_msgs::rtcm_t>(std::span(buf_.data(), n));
                         if (m) {
                           udp.push_back(*m);
                         } else {
                           ++undecodable;
                         }
                         receive();
                       });
  }
  asio::ip::udp::socket udp_;
  std::array<std::uint8_t, 65536> buf_{};
  Subscription sub_;
};

RtcmRelayOptions options_for(const std::string& url, const Receiver& rx) {
  RtcmRelayOptions o;
  o.source = RtcmSource::parse(url);
  o.udp_address = test::udp_link_address();
  o.udp_port = rx.udp_port();
  o.backoff_initial = 50ms;
  o.backoff_max = 400ms;
  return o;
}

std::vector<Bytes> frames_in(const std::vector<aerie_msgs::rtcm_t>& msgs) {
  std::vector<Bytes> out;
  for (const auto& m : msgs) out.emplace_back(m.frame.begin(), m.frame.end());
  return out;
}

// Both links carried exactly `expected`, in order, relay_seq 1.., same header on both.
void expect_both_links(const Receiver& rx, const std::vector<Bytes>& expected) {
  EXPECT_EQ(frames_in(rx.lcm), expected);
  EXPECT_EQ(frames_in(rx.udp), expected);
  ASSERT_EQ(rx.lcm.size(), rx.udp.size());
  for (std::size_t i = 0; i < rx.lcm.size(); ++i) {
    EXPECT_EQ(rx.lcm[i].relay_seq, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(rx.udp[i].relay_seq, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(rx.lcm[i].link, aerie_msgs::rtcm_t::LINK_LCM);
    EXPECT_EQ(rx.udp[i].link, aerie_msgs::rtcm_t::LINK_UDP_BROADCAST);
    EXPECT_EQ(rx.lcm[i].header.utime, rx.udp[i].header.utime);
    EXPECT_EQ(rx.lcm[i].header.sender, aerie_msgs::header_t::GROUND_STATION);
    EXPECT_EQ(rx.lcm[i].length, static_cast<std::int32_t>(rx.lcm[i].frame.size()));
  }
  EXPECT_EQ(rx.undecodable, 0);
}

struct Fixture : ::testing::Test {
  RealtimeExecutor ex;
  InProcessBus bus{ex};
  Receiver rx{bus, ex.io_context()};
  bool got(std::size_t n) const { return rx.lcm.size() >= n && rx.udp.size() >= n; }
};

using RtcmRelayTest = Fixture;

TEST_F(RtcmRelayTest, TcpCaptureGivesExactlyTheValidFramesOnBothLinks) {
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const auto expected = frames_of(stream);
  ASSERT_EQ(expected.size(), 192u);
  TcpFeeder server(ex.io_context(), {stream}, true, 11);
  RtcmRelay relay(bus, ex, options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(192); }, 20s));
  run_until(
      ex, [] { return false; }, 50ms);  // nothing more comes
  expect_both_links(rx, expected);
  const RtcmRelayHealth h = relay.health();
  EXPECT_EQ(h.source.state, RtcmSourceState::kConnected);
  EXPECT_EQ(h.source.bytes, stream.size());
  EXPECT_EQ(h.source.frames, 192u);
  EXPECT_EQ(h.source.skipped_bytes, 344u);
  EXPECT_EQ(h.source.crc_errors, 0u);
  EXPECT_EQ(h.source.reconnects, 0u);
  EXPECT_EQ(h.lcm.frames, 192u);
  EXPECT_EQ(h.udp.frames, 192u);
  EXPECT_EQ(h.udp.send_failures, 0u);
  EXPECT_EQ(h.lcm.bytes, stream.size() - 344);
  EXPECT_GT(h.source.bytes_per_s, 0.0);
  EXPECT_GT(h.source.frames_per_s, 0.0);
  ASSERT_TRUE(h.source.last_frame_age.has_value());
  EXPECT_LT(*h.source.last_frame_age, 5s);
  EXPECT_EQ(h.last_relay_seq, 192);
}

TEST_F(RtcmRelayTest, AgentsPassEachFrameOnceFromBothLinks) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  TcpFeeder server(ex.io_context(), {stream}, true, 12);
  RtcmRelay relay(bus, ex, options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx));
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
  RtcmRelay relay(bus, ex, o);
  EXPECT_TRUE(run_until(
      ex, [&] { return first_got == 2 && other_got == 2; }, 5s))
      << first_got << " " << other_got;
}

TEST_F(RtcmRelayTest, GarbageBetweenFramesIsCountedAndSkipped) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> len(0, 30);
  Bytes stream;
  std::uint64_t garbage = 0;
  for (const auto& f : frames) {
    const int n = len(rng);
    for (int i = 0; i < n; ++i) {
      stream.push_back(i % 7 == 0 ? rtcm3::kPreamble : static_cast<std::uint8_t>(byte(rng)));
    }
    garbage += static_cast<std::uint64_t>(n);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  TcpFeeder server(ex.io_context(), {stream}, true, 4);
  RtcmRelay relay(bus, ex, options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(frames.size()); }, 20s));
  expect_both_links(rx, frames);
  const auto h = relay.health();
  EXPECT_EQ(h.source.skipped_bytes, garbage);
  EXPECT_GT(h.source.crc_errors, 0u);
  EXPECT_EQ(h.source.frames, frames.size());
}

TEST_F(RtcmRelayTest, StalledSourceIsClosedAndReconnected) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  const std::vector<Bytes> first(frames.begin(), frames.begin() + 40);
  const std::vector<Bytes> rest(frames.begin() + 40, frames.end());
  // First connection: 40 frames, then silence with the socket open. Second: the rest.
  TcpFeeder server(ex.io_context(), {concat(first), concat(rest)}, true, 5);
  RtcmRelayOptions o = options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx);
  o.stall_timeout = 300ms;
  RtcmRelay relay(bus, ex, o);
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
  RtcmRelay relay(bus, ex, options_for("tcp://127.0.0.1:" + std::to_string(port), rx));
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

TEST_F(RtcmRelayTest, FileIsReplayedAtTheConfiguredRate) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  const auto t0 = std::chrono::steady_clock::now();
  RtcmRelay relay(bus, ex,
                  options_for("file://" + capture_path("bend_orgn.rtcm3") + "?rate=20000", rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return relay.health().source.state == RtcmSourceState::kFinished; }, 20s));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run_until(
      ex, [&] { return got(100); }, 2s);
  expect_both_links(rx, frames_of(stream));
  // 11400 bytes at 20000 bytes/s: 0.57 s.
  EXPECT_GT(took, 0.45);
  EXPECT_LT(took, 3.0);
  const auto h = relay.health();
  EXPECT_EQ(h.source.bytes, stream.size());
  EXPECT_EQ(h.source.skipped_bytes, 34u);  // 33 between frames and the trailing newline
}

TEST_F(RtcmRelayTest, UnthrottledLoopedFileKeepsRelaying) {
  RtcmRelay relay(bus, ex,
                  options_for("file://" + capture_path("standard_examples.rtcm3") + "?loop=1", rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(20); }, 10s));
  EXPECT_EQ(rtcm3::message_type(rx.lcm[2].frame), 1029);
  EXPECT_EQ(rtcm3::message_type(rx.lcm[3].frame), 1005);
}

TEST_F(RtcmRelayTest, UdpSourceDatagramsAreFramed) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  RtcmRelay relay(bus, ex, options_for("udp://127.0.0.1:0", rx));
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
  RtcmRelay relay(bus, ex, options_for("serial://" + slave + "?baud=115200", rx));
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

TEST(RtcmRelayConfig, BadInputIsRefusedWithAClearError) {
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

  RealtimeExecutor ex;
  InProcessBus bus(ex);
  RtcmRelayOptions o;
  o.source = RtcmSource::parse("file:///no/such/capture.rtcm3");
  o.udp_address = "127.0.0.1";
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, o); }).find("/no/such/capture.rtcm3"),
            std::string::npos);
  o.source = RtcmSource::parse("serial:///dev/no-such-tty");
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, o); }).find("/dev/no-such-tty"), std::string::npos);
  {
    // A writable regular file is no terminal.
    char not_a_tty[] = "/tmp/aerie-not-a-tty-XXXXXX";
    const int fd = mkstemp(not_a_tty);
    ASSERT_GE(fd, 0);
    ::close(fd);
    o.source = RtcmSource::parse(std::string("serial://") + not_a_tty);
    EXPECT_NE(message([&] { RtcmRelay r(bus, ex, o); }).find("is not a serial device"),
              std::string::npos);
    std::filesystem::remove(not_a_tty);
  }
  o.source = RtcmSource::parse("file://" + capture_path("standard_examples.rtcm3"));
  o.udp_address = "192.168.1.256";
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, o); }).find("192.168.1.256"), std::string::npos);
  o.udp_address = "127.0.0.1";
  o.source = RtcmSource::parse("udp://127.0.0.1:0");
  o.source.address = "not-an-ip";
  EXPECT_NE(message([&] { RtcmRelay r(bus, ex, o); }).find("not-an-ip"), std::string::npos);

  EXPECT_EQ(RtcmSource::parse("udp://:2101").url(), "udp://0.0.0.0:2101");
  EXPECT_EQ(RtcmSource::parse("tcp://[::1]:2101").url(), "tcp://[::1]:2101");
  EXPECT_EQ(RtcmSource::parse("serial:///dev/ttyUSB0").baud, 115200);
  const RtcmSource f = RtcmSource::parse("file://a.rtcm3?rate=1000&loop=1");
  EXPECT_EQ(f.rate_bytes_per_s, 1000);
  EXPECT_TRUE(f.loop);
}

// RTKLIB's str2str in the chain: the test's server (the base receiver) -> str2str
// (tcpcli in, tcpsvr out) -> relay. str2str reads its input as soon as it starts, so the base
// streams only once the relay is connected to str2str's output.
TEST_F(RtcmRelayTest, ThroughRtklibStr2str) {
  const std::string str2str = STR2STR;
  if (str2str.empty() || !std::filesystem::exists(str2str)) {
    GTEST_SKIP() << "str2str not found (apt-get install rtklib; deploy/install-deps.sh does)";
  }
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  std::uint16_t out_port = 0;
  {
    asio::ip::tcp::acceptor probe(ex.io_context(),
                                  asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
    out_port = probe.local_endpoint().port();
  }
  RtcmRelay* relay_ptr = nullptr;
  TcpFeeder base(ex.io_context(), {stream}, true, 8);
  // Start the base 300 ms after the relay's connection, once str2str has taken it on.
  std::optional<Time> connected;
  base.gate = [&] {
    if (relay_ptr == nullptr || relay_ptr->health().source.state != RtcmSourceState::kConnected) {
      return false;
    }
    if (!connected) connected = ex.now();
    return ex.now() - *connected > 300ms;
  };
  ChildProcess s2s({str2str, "-in", "tcpcli://127.0.0.1:" + std::to_string(base.port()), "-out",
                    "tcpsvr://:" + std::to_string(out_port)});
  RtcmRelay relay(bus, ex, options_for("tcp://127.0.0.1:" + std::to_string(out_port), rx));
  relay_ptr = &relay;
  const bool ok = run_until(
      ex, [&] { return got(192); }, 30s);
  s2s.signal(SIGINT);
  ASSERT_TRUE(ok) << "got " << rx.lcm.size() << " frames through str2str";
  expect_both_links(rx, frames_of(stream));
  EXPECT_EQ(relay.health().source.crc_errors, 0u);
}

}  // namespace
}  // namespace aerie
