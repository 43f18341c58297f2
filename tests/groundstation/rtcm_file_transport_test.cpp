// The relay reading a file:// source: throttled to a rate, and unthrottled in a loop.
#include "groundstation/rtcm_file_transport.hpp"

#include <chrono>

#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

TEST_F(RtcmRelayTest, FileIsReplayedAtTheConfiguredRate) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  const auto t0 = std::chrono::steady_clock::now();
  RtcmRelay relay(bus, ex, relay_signer(),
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
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("file://" + capture_path("standard_examples.rtcm3") + "?loop=1", rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(20); }, 10s));
  EXPECT_EQ(rtcm3::message_type(rx.lcm[2].frame), 1029);
  EXPECT_EQ(rtcm3::message_type(rx.lcm[3].frame), 1005);
}

}  // namespace
}  // namespace aerie::rtcm_test
