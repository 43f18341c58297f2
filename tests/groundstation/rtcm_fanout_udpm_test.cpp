// The relay's fan-out on the wire: a real aerie-gs over real LCM udpm (a private network
// namespace, see udpm_main.cpp), three agents up (signed heartbeats), one listener per agent on
// the broadcast second link. Each frame of the capture must make exactly one LCM message on
// the bus and one datagram on the link, whatever the number of vehicles: never N per vehicle.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/write.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/rtcm3.hpp"
#include "protocol/signing.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
namespace asio = boost::asio;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// One agent's listener on the second link's port (shared with the others: SO_REUSEADDR).
class LinkListener {
 public:
  LinkListener(asio::io_context& io, std::uint16_t port) : socket_(io) {
    socket_.open(asio::ip::udp::v4());
    socket_.set_option(asio::socket_base::reuse_address(true));
    socket_.set_option(asio::socket_base::receive_buffer_size(4 << 20));
    socket_.bind({asio::ip::address_v4::any(), port});
    receive();
  }
  std::vector<std::int64_t> seqs;  // relay_seq of every datagram, in arrival order

 private:
  void receive() {
    socket_.async_receive(asio::buffer(buf_),
                          [this](const boost::system::error_code& ec, std::size_t n) {
                            if (ec) return;
                            if (auto m = decode<aerie_msgs::rtcm_t>(std::span(buf_.data(), n)))
                              seqs.push_back(m->relay_seq);
                            receive();
                          });
  }
  asio::ip::udp::socket socket_;
  std::array<std::uint8_t, 65536> buf_{};
};

TEST(RtcmFanoutUdpm, OnePacketPerFramePerLinkWithThreeAgents) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const fs::path dir =
      fs::temp_directory_path() / ("aerie_rtcm_fanout_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  using H = aerie_msgs::header_t;
  std::vector<RosterNode> nodes;
  std::vector<Signer> agents;
  const PrivateKey gs_key = PrivateKey::generate();
  gs_key.save(dir / "gs.key");
  nodes.push_back({H::GROUND_STATION, Role::kGroundStation, gs_key.public_key()});
  for (int id = 1; id <= 3; ++id) {
    const PrivateKey k = PrivateKey::generate();
    nodes.push_back({id, Role::kAgent, k.public_key()});
    agents.emplace_back(id, k);
  }
  std::ofstream(dir / "fleet.yaml") << Roster(nodes).yaml();

  const std::string capture =
      slurp(fs::path(AERIE_SOURCE_DIR) / "tests/data/rtcm/bend_rtcm32.rtcm3");
  std::size_t frames = 0;
  rtcm3::Framer framer;
  framer.feed(std::span(reinterpret_cast<const std::uint8_t*>(capture.data()), capture.size()),
              [&](std::span<const std::uint8_t>) { ++frames; });
  ASSERT_EQ(frames, 192u);

  RealtimeExecutor ex;
  const std::string url = test::udpm_url(7670);
  LcmBus bus(url);
  bus.attach(ex);
  // The base receiver: a TCP server that sends the capture once `release` is set.
  asio::ip::tcp::acceptor base(ex.io_context(), {asio::ip::make_address("127.0.0.1"), 0});
  asio::ip::tcp::socket base_conn(ex.io_context());
  bool accepted = false;
  base.async_accept(base_conn, [&](const boost::system::error_code& ec) { accepted = !ec; });
  std::uint16_t link_port = 0;
  {
    asio::ip::udp::socket probe(ex.io_context(), {asio::ip::address_v4::any(), 0});
    link_port = probe.local_endpoint().port();
  }
  std::vector<std::unique_ptr<LinkListener>> listeners;
  for (int i = 0; i < 3; ++i)
    listeners.push_back(std::make_unique<LinkListener>(ex.io_context(), link_port));
  std::vector<std::int64_t> lcm_seqs;
  auto sub = subscribe<aerie_msgs::rtcm_t>(
      bus, std::string(channels::kRtcm),
      [&](const aerie_msgs::rtcm_t& m, std::string_view) { lcm_seqs.push_back(m.relay_seq); });
  std::optional<aerie_msgs::rtcm_relay_health_t> health;
  int health_after_all = 0;
  auto health_sub = subscribe<aerie_msgs::rtcm_relay_health_t>(
      bus, std::string(channels::kRtcmHealth),
      [&](const aerie_msgs::rtcm_relay_health_t& m, std::string_view) {
        health = m;
        if (m.last_relay_seq >= 192) ++health_after_all;
      });
  std::vector<std::unique_ptr<HeartbeatNode>> beats;
  for (const auto& a : agents) {
    beats.push_back(
        std::make_unique<HeartbeatNode>(bus, ex, a, aerie_msgs::heartbeat_t::ROLE_AGENT, 200ms));
  }

  const fs::path log = dir / "gs.log";
  ChildProcess gs({"/bin/sh", "-c",
                   "exec " + std::string(AERIE_BIN_DIR) + "/aerie-gs --bus '" + url + "' --key " +
                       (dir / "gs.key").string() + " --fleet " + (dir / "fleet.yaml").string() +
                       " --http off --status-period 0.2 --rtcm-source tcp://127.0.0.1:" +
                       std::to_string(base.local_endpoint().port()) +
                       " --rtcm-udp-address 127.255.255.255 --rtcm-udp-port " +
                       std::to_string(link_port) + " --duration 60 >" + log.string() + " 2>&1"});
  const auto run_until = [&](const std::function<bool()>& done, Duration timeout) {
    auto check = ex.every(5ms, [&] {
      if (done()) ex.stop();
    });
    ex.run_for(timeout);
    return done();
  };
  // The ground station sees the three agents up before the base sends anything.
  ASSERT_TRUE(run_until(
      [&] { return accepted && slurp(log).find("fleet: 3 MAVs, 3 up") != std::string::npos; }, 30s))
      << slurp(log);
  asio::write(base_conn, asio::buffer(capture));
  // Two health reports after the last frame: anything sent twice would have come by then.
  const bool all = run_until([&] { return health_after_all >= 2; }, 30s);
  gs.terminate();
  ASSERT_TRUE(all) << slurp(log);
  std::vector<std::int64_t> expected(192);
  for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = static_cast<std::int64_t>(i + 1);
  EXPECT_EQ(lcm_seqs, expected) << "LCM messages on " << channels::kRtcm;
  for (std::size_t i = 0; i < listeners.size(); ++i) {
    EXPECT_EQ(listeners[i]->seqs, expected) << "datagrams at agent listener " << i + 1;
  }
  ASSERT_TRUE(health);
  EXPECT_EQ(health->lcm.frames, 192);
  EXPECT_EQ(health->udp.frames, 192);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aerie
