// The relay's core in a lockstep run: one process, the simulated clock, the InProcessBus, the
// second link a function handing the datagrams to the agents' second-link input. A simulated
// base (a capture played at a fixed byte rate, or sim::RtcmBase) feeds it through feed().
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/rtcm3.hpp"
#include "protocol/rtcm_dedup.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

Bytes read_capture(const std::string& name) {
  const std::string path = std::string(AERIE_SOURCE_DIR) + "/tests/data/rtcm/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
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

const Time kStart = from_utime(1'760'000'000'000'000);

// One lockstep run: a base playing `stream` at `rate` [bytes/s] in 10 ms chunks into the core;
// agents hear both links (the LCM link through the bus, the second link through the sink) and
// pass frames through an RtcmDedup each.
struct LockstepRelay {
  explicit LockstepRelay(Bytes stream_, double rate = 1000, bool second_link = true)
      : stream(std::move(stream_)),
        ex(kStart),
        bus(ex),
        core(bus, ex, signer, core_options(),
             second_link ? RtcmDatagramSink(
                               [this](std::span<const std::uint8_t> d) { return on_datagram(d); })
                         : RtcmDatagramSink{}) {
    sub = subscribe<aerie_msgs::rtcm_t>(bus, std::string(channels::kRtcm),
                                        [this](const aerie_msgs::rtcm_t& m, std::string_view) {
                                          lcm.push_back(m);
                                          if (dedup.accept(m)) passed.push_back(m.frame);
                                        });
    chunk = static_cast<std::size_t>(rate / 100);
    base = ex.every(10ms, [this] {
      if (sent >= stream.size()) return;
      const std::size_t n = std::min(chunk, stream.size() - sent);
      core.feed(std::span(stream).subspan(sent, n));
      sent += n;
    });
  }
  static RtcmRelayCoreOptions core_options() {
    RtcmRelayCoreOptions o;
    o.source_name = "sim://base";
    return o;
  }
  bool on_datagram(std::span<const std::uint8_t> d) {
    if (refuse_second_link) return false;
    auto m = decode<aerie_msgs::rtcm_t>(d);
    if (!m) {
      ++undecodable;
      return true;
    }
    udp.push_back(*m);
    if (dedup.accept(*m)) passed.push_back(m->frame);
    return true;
  }

  Bytes stream;
  LockstepExecutor ex;
  InProcessBus bus;
  Signer signer{aerie_msgs::header_t::GROUND_STATION,
                simulation_key(aerie_msgs::header_t::GROUND_STATION)};
  RtcmRelayCore core;
  RtcmDedup dedup;
  std::vector<aerie_msgs::rtcm_t> lcm, udp;
  std::vector<std::vector<std::uint8_t>> passed;
  int undecodable = 0;
  bool refuse_second_link = false;
  std::size_t chunk = 0;
  std::size_t sent = 0;
  Subscription sub;
  TimerHandle base;
};

std::vector<Bytes> frames_in(const std::vector<aerie_msgs::rtcm_t>& msgs) {
  std::vector<Bytes> out;
  for (const auto& m : msgs) out.emplace_back(m.frame.begin(), m.frame.end());
  return out;
}

TEST(RtcmRelayCore, LockstepCarriesEveryFrameOnBothLinksWithOneRelaySeq) {
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const auto expected = frames_of(stream);
  LockstepRelay r(stream);
  r.ex.run_for(from_seconds(static_cast<double>(stream.size()) / 1000 + 1));
  EXPECT_EQ(frames_in(r.lcm), expected);
  EXPECT_EQ(frames_in(r.udp), expected);
  ASSERT_EQ(r.lcm.size(), r.udp.size());
  for (std::size_t i = 0; i < r.lcm.size(); ++i) {
    EXPECT_EQ(r.lcm[i].relay_seq, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(r.udp[i].relay_seq, r.lcm[i].relay_seq);
    EXPECT_EQ(r.lcm[i].header.utime, r.udp[i].header.utime);
    EXPECT_EQ(r.lcm[i].header.seq, r.udp[i].header.seq);
    EXPECT_EQ(r.lcm[i].link, aerie_msgs::rtcm_t::LINK_LCM);
    EXPECT_EQ(r.udp[i].link, aerie_msgs::rtcm_t::LINK_UDP_BROADCAST);
    // Stamped in simulated time: on the base's 10 ms ticks.
    EXPECT_EQ((r.lcm[i].header.utime - to_utime(kStart)) % 10'000, 0);
  }
  // The agent's dedup passes each frame once.
  EXPECT_EQ(r.passed.size(), expected.size());
  EXPECT_EQ(r.dedup.stats().duplicates, expected.size());
  EXPECT_EQ(r.undecodable, 0);
  const RtcmRelayHealth h = r.core.health();
  EXPECT_EQ(h.source.url, "sim://base");
  EXPECT_EQ(h.source.state, RtcmSourceState::kConnected);
  EXPECT_EQ(h.source.frames, expected.size());
  EXPECT_EQ(h.lcm.frames, expected.size());
  EXPECT_EQ(h.udp.frames, expected.size());
  EXPECT_TRUE(h.udp.enabled);
  EXPECT_EQ(h.last_relay_seq, static_cast<std::int64_t>(expected.size()));
}

// Everything the agents received, as bytes, for comparing runs.
Bytes trace(const LockstepRelay& r) {
  Bytes out;
  for (const auto* v : {&r.lcm, &r.udp}) {
    for (const auto& m : *v) {
      const Bytes b = encode(m);
      out.insert(out.end(), b.begin(), b.end());
    }
  }
  return out;
}

TEST(RtcmRelayCore, LockstepRunsAreIdentical) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  LockstepRelay a(stream, 1500);
  LockstepRelay b(stream, 1500);
  a.ex.run_for(10s);
  b.ex.run_for(10s);
  ASSERT_FALSE(a.lcm.empty());
  EXPECT_EQ(trace(a), trace(b));
  const auto ha = to_message(a.core.health());
  const auto hb = to_message(b.core.health());
  EXPECT_EQ(encode(ha), encode(hb));
}

TEST(RtcmRelayCore, RatesAndAgesAreInSimulatedTime) {
  // Loop the capture so the base sends exactly 1000 bytes/s for 20 s.
  const Bytes one = read_capture("bend_orgn.rtcm3");
  const std::size_t frames_per_copy = frames_of(one).size();
  Bytes stream;
  for (int i = 0; i < 3; ++i) stream.insert(stream.end(), one.begin(), one.end());
  LockstepRelay r(stream, 1000);
  r.ex.run_for(20s);  // 20 000 of 34 200 bytes: still streaming
  RtcmRelayHealth h = r.core.health();
  EXPECT_NEAR(h.source.bytes_per_s, 1000, 25);
  const double frames_per_s = 1000.0 * static_cast<double>(frames_per_copy) / one.size();
  EXPECT_NEAR(h.source.frames_per_s, frames_per_s, 1.0);
  EXPECT_NEAR(h.lcm.frames_per_s, frames_per_s, 1.0);
  EXPECT_NEAR(h.udp.frames_per_s, frames_per_s, 1.0);
  EXPECT_LT(h.lcm.bytes_per_s, h.source.bytes_per_s);  // frames only, not the garbage
  EXPECT_GT(h.lcm.bytes_per_s, 900);
  // Cut the base: the ages grow with simulated time, exactly.
  r.base.reset();
  const Time last = from_utime(r.lcm.back().header.utime);
  r.ex.run_for(7s);
  h = r.core.health();
  ASSERT_TRUE(h.source.last_frame_age.has_value());
  EXPECT_EQ(*h.source.last_frame_age, r.ex.now() - last);
  EXPECT_EQ(*h.lcm.last_frame_age, r.ex.now() - last);
  EXPECT_EQ(*h.udp.last_frame_age, r.ex.now() - last);
  EXPECT_EQ(h.source.bytes_per_s, 0.0);  // nothing in the last 5 s window
  EXPECT_EQ(h.lcm.frames_per_s, 0.0);
  const auto m = to_message(h);
  EXPECT_NEAR(m.last_frame_age, to_seconds(r.ex.now() - last), 1e-9);
  EXPECT_EQ(m.source_state, aerie_msgs::rtcm_relay_health_t::CONNECTED);
  // What a listener on the bus makes of the message is the health it was made of.
  const RtcmRelayHealth back = from_message(m);
  EXPECT_EQ(back.source.state, RtcmSourceState::kConnected);
  EXPECT_EQ(back.source.frames, h.source.frames);
  EXPECT_EQ(back.udp.frames, h.udp.frames);
  ASSERT_TRUE(back.lcm.last_frame_age.has_value());
  EXPECT_NEAR(to_seconds(*back.lcm.last_frame_age), to_seconds(*h.lcm.last_frame_age), 1e-6);
  EXPECT_EQ(encode(to_message(back)), encode(m));
}

TEST(RtcmRelayCore, CrcGarbageIsCountedAndDroppedAndTheStreamResynchronises) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  Bytes stream;
  std::uint64_t corrupted = 0;
  std::size_t expected_frames = 0;
  std::vector<Bytes> expected;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    Bytes f = frames[i];
    if (i % 10 == 3) {
      f[f.size() / 2] ^= 0x5a;  // one corrupted byte: the CRC fails
      ++corrupted;
    } else {
      ++expected_frames;
      expected.push_back(f);
    }
    stream.insert(stream.end(), f.begin(), f.end());
    stream.insert(stream.end(), {0xd3, 0x00, 0x13, 0x42});  // a false preamble and junk
  }
  LockstepRelay r(stream, 2000);
  r.ex.run_for(from_seconds(static_cast<double>(stream.size()) / 2000 + 1));
  r.core.finish();
  EXPECT_EQ(frames_in(r.lcm), expected);
  EXPECT_EQ(frames_in(r.udp), expected);
  const auto h = r.core.health();
  EXPECT_GE(h.source.crc_errors, corrupted);
  EXPECT_EQ(h.source.frames, expected_frames);
  EXPECT_EQ(h.source.state, RtcmSourceState::kFinished);
  std::uint64_t valid_bytes = 0;
  for (const auto& f : expected) valid_bytes += f.size();
  EXPECT_EQ(h.source.skipped_bytes, stream.size() - valid_bytes);
  // relay_seq counts relayed frames only: no gaps where frames were dropped.
  EXPECT_EQ(r.lcm.back().relay_seq, static_cast<std::int64_t>(expected_frames));
  // Random garbage alone never crashes nor sends anything.
  LockstepRelay g({}, 1000);
  std::mt19937 rng(9);
  Bytes junk(200000);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng() % 8 == 0 ? 0xd3 : rng());
  g.core.feed(junk);
  g.core.finish();
  g.ex.run_for(1s);
  EXPECT_EQ(g.core.health().source.skipped_bytes, junk.size());
  EXPECT_GT(g.core.health().source.crc_errors, 0u);
  EXPECT_TRUE(g.lcm.empty());
  EXPECT_TRUE(g.udp.empty());
}

TEST(RtcmRelayCore, SecondLinkFailuresAreCountedAndTheOtherLinkCarriesOn) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  const auto expected = frames_of(stream);
  LockstepRelay r(stream, 2000);
  r.refuse_second_link = true;
  r.ex.run_for(10s);
  EXPECT_EQ(frames_in(r.lcm), expected);
  EXPECT_TRUE(r.udp.empty());
  EXPECT_EQ(r.passed.size(), expected.size());
  auto h = r.core.health();
  EXPECT_EQ(h.udp.send_failures, expected.size());
  EXPECT_EQ(h.udp.frames, 0u);
  EXPECT_FALSE(h.udp.last_frame_age.has_value());
  EXPECT_EQ(to_message(h).udp.last_frame_age, -1.0);
  // Without a sink the second link is off.
  LockstepRelay off(stream, 2000, /*second_link=*/false);
  off.ex.run_for(10s);
  EXPECT_EQ(frames_in(off.lcm), expected);
  h = off.core.health();
  EXPECT_FALSE(h.udp.enabled);
  EXPECT_EQ(h.udp.send_failures, 0u);
  EXPECT_FALSE(to_message(h).udp.enabled);
}

TEST(RtcmRelayCore, BadOptionsAreRefused) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  RtcmRelayCoreOptions o;
  o.rate_window = Duration::zero();
  const Signer signer(aerie_msgs::header_t::GROUND_STATION,
                      simulation_key(aerie_msgs::header_t::GROUND_STATION));
  EXPECT_THROW(RtcmRelayCore(bus, ex, signer, o), std::invalid_argument);
  EXPECT_THROW(RtcmHealthPublisher(bus, ex, {}), std::invalid_argument);
  EXPECT_THROW(RtcmHealthPublisher(
                   bus, ex, [] { return RtcmRelayHealth{}; }, Duration::zero()),
               std::invalid_argument);
}

TEST(RtcmHealthPublisher, PublishesTheRelayHealthAt1HzOnItsChannel) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  LockstepRelay r(stream, 1000);
  RtcmHealthPublisher pub(r.bus, r.ex, [&] { return r.core.health(); });
  std::vector<aerie_msgs::rtcm_relay_health_t> got;
  std::vector<Time> when;
  auto sub = subscribe<aerie_msgs::rtcm_relay_health_t>(
      r.bus, std::string(channels::kRtcmHealth),
      [&](const aerie_msgs::rtcm_relay_health_t& m, std::string_view) {
        got.push_back(m);
        when.push_back(r.ex.now());
      });
  r.ex.run_for(5500ms);
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(pub.published(), 5u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header.utime, to_utime(kStart + std::chrono::seconds(i + 1)));
    EXPECT_EQ(got[i].header.sender, aerie_msgs::header_t::GROUND_STATION);
    EXPECT_EQ(got[i].header.seq, static_cast<std::int64_t>(i + 1));
  }
  // The newest message says what the relay said at that time.
  const auto& m = got.back();
  EXPECT_EQ(m.source_url, "sim://base");
  EXPECT_EQ(m.source_state, aerie_msgs::rtcm_relay_health_t::CONNECTED);
  EXPECT_GT(m.frames, 0);
  EXPECT_EQ(m.last_relay_seq, m.frames);
  EXPECT_EQ(m.lcm.frames, m.frames);
  EXPECT_EQ(m.udp.frames, m.frames);
  EXPECT_TRUE(m.udp.enabled);
  EXPECT_NEAR(m.bytes_per_s, 1000, 25);
  EXPECT_GE(m.last_frame_age, 0.0);
  EXPECT_LT(m.last_frame_age, 1.0);
  // 499 base ticks of 10 bytes: the base's tick at 5 s was scheduled (at 4.99 s) after the health
  // tick at 5 s (at 4 s), so it runs after it: deterministic order.
  EXPECT_EQ(m.bytes, 4990);
}

TEST(RtcmRelayHealthMessage, MapsEveryStateAndUnsetAges) {
  RtcmRelayHealth h;
  h.source.url = "tcp://127.0.0.1:2101";
  h.source.last_error = "no data for 10.0 s";
  h.source.reconnects = 3;
  h.udp.enabled = false;
  using M = aerie_msgs::rtcm_relay_health_t;
  const std::pair<RtcmSourceState, std::int8_t> states[] = {
      {RtcmSourceState::kConnecting, M::CONNECTING},
      {RtcmSourceState::kConnected, M::CONNECTED},
      {RtcmSourceState::kWaitingToReconnect, M::WAITING_TO_RECONNECT},
      {RtcmSourceState::kFinished, M::FINISHED}};
  for (const auto& [s, v] : states) {
    h.source.state = s;
    const M m = to_message(h);
    EXPECT_EQ(m.source_state, v);
    EXPECT_EQ(constant_name<M>(m.source_state), std::string(name_of(s)));
  }
  const M m = to_message(h);
  EXPECT_EQ(m.source_url, h.source.url);
  EXPECT_EQ(m.last_error, h.source.last_error);
  EXPECT_EQ(m.reconnects, 3);
  EXPECT_EQ(m.last_frame_age, -1.0);
  EXPECT_EQ(m.lcm.last_frame_age, -1.0);
  EXPECT_FALSE(m.udp.enabled);
  // It round-trips through the codec.
  auto back = decode<M>(encode(m));
  ASSERT_TRUE(back);
  EXPECT_EQ(encode(*back), encode(m));
}

}  // namespace
}  // namespace aerie
