// Shared by the relay's tests (rtcm_*_test.cpp): the RTCM captures of tests/data/rtcm, a TCP
// server standing in for the base receiver, and a receiver of both links as the agents hear them.
// All on a RealtimeExecutor with the in-process bus; UDP on loopback (see netns.hpp).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "groundstation/rtcm_relay.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/rtcm3.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"
#include "tests/groundstation/netns.hpp"

namespace aerie::rtcm_test {

namespace asio = boost::asio;
using namespace std::chrono_literals;

// The ground station's signer, as the relay signs every frame.
inline const Signer& relay_signer() {
  static const Signer s(aerie_msgs::header_t::GROUND_STATION,
                        simulation_key(aerie_msgs::header_t::GROUND_STATION));
  return s;
}
using Bytes = std::vector<std::uint8_t>;

inline std::string capture_path(const std::string& name) {
  return std::string(AERIE_SOURCE_DIR) + "/tests/data/rtcm/" + name;
}

inline Bytes read_capture(const std::string& name) {
  std::ifstream in(capture_path(name), std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + capture_path(name));
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

inline std::vector<Bytes> frames_of(const Bytes& stream) {
  std::vector<Bytes> out;
  rtcm3::Framer f;
  const auto keep = [&](std::span<const std::uint8_t> s) { out.emplace_back(s.begin(), s.end()); };
  f.feed(stream, keep);
  f.finish(keep);
  return out;
}

inline Bytes concat(const std::vector<Bytes>& parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Runs the executor until `done` holds (checked every 2 ms) or `timeout` passes.
inline bool run_until(RealtimeExecutor& ex, const std::function<bool()>& done, Duration timeout) {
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

inline RtcmRelayOptions options_for(const std::string& url, const Receiver& rx) {
  RtcmRelayOptions o;
  o.source = RtcmSource::parse(url);
  o.udp_address = test::udp_link_address();
  o.udp_port = rx.udp_port();
  o.backoff_initial = 50ms;
  o.backoff_max = 400ms;
  return o;
}

inline std::vector<Bytes> frames_in(const std::vector<aerie_msgs::rtcm_t>& msgs) {
  std::vector<Bytes> out;
  for (const auto& m : msgs) out.emplace_back(m.frame.begin(), m.frame.end());
  return out;
}

// Both links carried exactly `expected`, in order, relay_seq 1.., same header on both.
inline void expect_both_links(const Receiver& rx, const std::vector<Bytes>& expected) {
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

}  // namespace aerie::rtcm_test
