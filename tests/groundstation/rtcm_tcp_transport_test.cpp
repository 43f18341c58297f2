// The relay reading a tcp:// source: real captures from a local TCP server, garbage between
// frames, and RTKLIB's str2str in the chain.
#include "groundstation/rtcm_tcp_transport.hpp"

#include <signal.h>

#include <filesystem>
#include <optional>

#include "protocol/child_process.hpp"

#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

TEST_F(RtcmRelayTest, TcpCaptureGivesExactlyTheValidFramesOnBothLinks) {
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const auto expected = frames_of(stream);
  ASSERT_EQ(expected.size(), 192u);
  TcpFeeder server(ex.io_context(), {stream}, true, 11);
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx));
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
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("tcp://127.0.0.1:" + std::to_string(server.port()), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(frames.size()); }, 20s));
  expect_both_links(rx, frames);
  const auto h = relay.health();
  EXPECT_EQ(h.source.skipped_bytes, garbage);
  EXPECT_GT(h.source.crc_errors, 0u);
  EXPECT_EQ(h.source.frames, frames.size());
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
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("tcp://127.0.0.1:" + std::to_string(out_port), rx));
  relay_ptr = &relay;
  const bool ok = run_until(
      ex, [&] { return got(192); }, 30s);
  s2s.signal(SIGINT);
  ASSERT_TRUE(ok) << "got " << rx.lcm.size() << " frames through str2str";
  expect_both_links(rx, frames_of(stream));
  EXPECT_EQ(relay.health().source.crc_errors, 0u);
}

}  // namespace
}  // namespace aerie::rtcm_test
