// The relay as an NTRIP client: NTRIP 1 and 2 answers of a scripted caster (raw and chunked),
// Basic authentication, GGA, reconnection, clear errors for 401, 404 and unknown mount points,
// and RTKLIB's str2str as the caster.
#include "groundstation/rtcm_ntrip_transport.hpp"

#include <signal.h>

#include <filesystem>

#include "groundstation/ntrip_protocol.hpp"
#include "protocol/child_process.hpp"
#include "tests/groundstation/ntrip_test_caster.hpp"
#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

std::string text_of(const Bytes& b) { return std::string(b.begin(), b.end()); }

std::string url_for(const ScriptedCaster& c, const std::string& mount,
                    const std::string& query = "") {
  return "ntrip://rover:s%40cret@127.0.0.1:" + std::to_string(c.port()) + "/" + mount + query;
}

const std::string kIcy = "ICY 200 OK\r\n";
const std::string kV2Head =
    "HTTP/1.1 200 OK\r\nNtrip-Version: Ntrip/2.0\r\nContent-Type: gnss/data\r\n"
    "Transfer-Encoding: chunked\r\n\r\n";

TEST_F(RtcmRelayTest, NtripV1StreamGivesEveryFrameOnBothLinks) {
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const auto expected = frames_of(stream);
  ScriptedCaster caster(ex.io_context(), {kIcy + text_of(stream)}, true, 5);
  RtcmRelay relay(bus, ex, relay_signer(), options_for(url_for(caster, "BASE", "?version=1"), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(expected.size()); }, 20s));
  expect_both_links(rx, expected);
  const auto h = relay.health();
  EXPECT_EQ(h.source.state, RtcmSourceState::kConnected);
  EXPECT_EQ(h.source.crc_errors, 0u);
  EXPECT_EQ(h.source.url,
            "ntrip://rover:***@127.0.0.1:" + std::to_string(caster.port()) + "/BASE?version=1");
  ASSERT_EQ(caster.received().size(), 1u);
  const std::string& req = caster.received()[0];
  EXPECT_EQ(req.rfind("GET /BASE HTTP/1.0\r\n", 0), 0u) << req;
  EXPECT_NE(req.find("Authorization: " + ntrip::basic_auth("rover", "s@cret") + "\r\n"),
            std::string::npos)
      << req;
  EXPECT_EQ(req.find("Ntrip-Version"), std::string::npos);
}

TEST_F(RtcmRelayTest, NtripV2ChunkedStreamGivesEveryFrameOnBothLinks) {
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const auto expected = frames_of(stream);
  ScriptedCaster caster(ex.io_context(), {kV2Head + ScriptedCaster::chunked(text_of(stream), 9)},
                        true, 6);
  RtcmRelay relay(bus, ex, relay_signer(), options_for(url_for(caster, "BASE"), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(expected.size()); }, 20s));
  expect_both_links(rx, expected);
  // The chunk-size lines are not RTCM: nothing outside the capture's own garbage was skipped.
  EXPECT_EQ(relay.health().source.skipped_bytes, 344u);
  EXPECT_EQ(relay.health().source.bytes, stream.size());
  const std::string& req = caster.received().at(0);
  EXPECT_EQ(req.rfind("GET /BASE HTTP/1.1\r\n", 0), 0u) << req;
  EXPECT_NE(req.find("Ntrip-Version: Ntrip/2.0\r\n"), std::string::npos) << req;
}

TEST_F(RtcmRelayTest, NtripReconnectsAfterTheCasterCloses) {
  const auto frames = frames_of(read_capture("bend_orgn.rtcm3"));
  const std::size_t half = frames.size() / 2;
  const Bytes first = concat({frames.begin(), frames.begin() + static_cast<long>(half)});
  const Bytes second = concat({frames.begin() + static_cast<long>(half), frames.end()});
  ScriptedCaster caster(
      ex.io_context(),
      {kIcy + text_of(first), kV2Head + ScriptedCaster::chunked(text_of(second), 2)}, false, 7);
  RtcmRelay relay(bus, ex, relay_signer(), options_for(url_for(caster, "BASE"), rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return got(frames.size()); }, 20s));
  expect_both_links(rx, frames);
  EXPECT_GE(relay.health().source.reconnects, 1u);
  EXPECT_NE(relay.health().source.last_error.find("closed by the caster"), std::string::npos)
      << relay.health().source.last_error;
}

// Runs the relay against a caster answering `answer` until it has failed once; returns its error.
std::string first_error(Fixture& f, const std::string& answer, const std::string& url_mount) {
  ScriptedCaster caster(f.ex.io_context(), {answer}, true, 1);
  RtcmRelay relay(f.bus, f.ex, relay_signer(), options_for(url_for(caster, url_mount), f.rx));
  run_until(
      f.ex, [&] { return !relay.health().source.last_error.empty(); }, 10s);
  EXPECT_EQ(relay.health().source.state, RtcmSourceState::kWaitingToReconnect);
  EXPECT_EQ(relay.health().source.frames, 0u);
  return relay.health().source.last_error;
}

TEST_F(RtcmRelayTest, NtripRefusalsAreNamed) {
  const std::string port_free = "caster 127.0.0.1:";
  const std::string e401 = first_error(
      *this, "HTTP/1.1 401 Unauthorized\r\nWWW-Authenticate: Basic realm=\"/BASE\"\r\n\r\n",
      "BASE");
  EXPECT_NE(e401.find("mount point 'BASE': 401 Unauthorized: the caster refused user 'rover'"),
            std::string::npos)
      << e401;
  const std::string table = "STR;OTHER;;RTCM 3;\r\nENDSOURCETABLE\r\n";
  const std::string e_unknown = first_error(
      *this,
      "SOURCETABLE 200 OK\r\nContent-Length: " + std::to_string(table.size()) + "\r\n\r\n" + table,
      "NOPE");
  EXPECT_NE(e_unknown.find("mount point 'NOPE': no such mount point (the caster answered with its "
                           "sourcetable"),
            std::string::npos)
      << e_unknown;
  const std::string e404 =
      first_error(*this, "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\n\r\n", "GONE");
  EXPECT_NE(e404.find("mount point 'GONE': 404 Not Found"), std::string::npos) << e404;
  const std::string e_garbage = first_error(*this, "hello there\r\n", "BASE");
  EXPECT_NE(e_garbage.find("not an NTRIP answer: 'hello there'"), std::string::npos) << e_garbage;
  EXPECT_NE(e_garbage.find(port_free), std::string::npos) << e_garbage;
}

TEST_F(RtcmRelayTest, NtripCasterThatIsNotUpIsRetried) {
  std::uint16_t port = 0;
  {
    asio::ip::tcp::acceptor probe(ex.io_context(), {asio::ip::make_address("127.0.0.1"), 0});
    port = probe.local_endpoint().port();
  }
  RtcmRelay relay(bus, ex, relay_signer(),
                  options_for("ntrip://127.0.0.1:" + std::to_string(port) + "/BASE", rx));
  ASSERT_TRUE(run_until(
      ex, [&] { return relay.health().source.reconnects >= 2; }, 10s));
  EXPECT_NE(relay.health().source.last_error.find(
                "connect to caster 127.0.0.1:" + std::to_string(port) + " mount point 'BASE'"),
            std::string::npos)
      << relay.health().source.last_error;
}

// Every GGA line the caster got from client 0, in order.
std::vector<std::string> gga_lines(const ScriptedCaster& c) {
  std::vector<std::string> out;
  if (c.received().empty()) return out;
  const std::string& all = c.received()[0];
  for (std::size_t at = all.find("$GPGGA"); at != std::string::npos;
       at = all.find("$GPGGA", at + 1)) {
    out.push_back(all.substr(at, all.find("\r\n", at) - at));
  }
  return out;
}

TEST_F(RtcmRelayTest, NtripSendsGgaFromTheConfiguredPositionThenFromTheStreams1006) {
  const Bytes stream = read_capture("bend_orgn.rtcm3");
  // A mount point that sends nothing (a VRS waiting for a position) still gets GGA.
  ScriptedCaster caster(ex.io_context(), {kIcy}, true, 3);
  RtcmSource src = RtcmSource::parse(url_for(caster, "VRS", "?gga=10.5,-20.25,30"));
  RtcmNtripTransport transport(ex, src, 30ms);
  Bytes got;
  bool connected = false;
  RtcmTransportHandlers h;
  h.connected = [&] { connected = true; };
  h.bytes = [&](std::span<const std::uint8_t> b) { got.insert(got.end(), b.begin(), b.end()); };
  h.failed = [&](const std::string& why) { ADD_FAILURE() << why; };
  h.finished = [] {};
  transport.open(h);
  ASSERT_TRUE(run_until(
      ex, [&] { return gga_lines(caster).size() >= 2; }, 10s));
  EXPECT_TRUE(connected);
  for (const auto& line : gga_lines(caster)) {
    EXPECT_NE(line.find(",1030.00000,N,02015.00000,W,1,12,1.0,30.000,M,"), std::string::npos)
        << line;
  }
  // A second caster connection streams the capture, whose 1006 then gives the position.
  transport.close();
  ScriptedCaster streaming(ex.io_context(), {kIcy + text_of(stream)}, true, 4);
  RtcmNtripTransport from_stream(
      ex, RtcmSource::parse(url_for(streaming, "VRS", "?gga=10.5,-20.25,30")), 30ms);
  from_stream.open(h);
  ASSERT_TRUE(run_until(
      ex,
      [&] {
        const auto lines = gga_lines(streaming);
        return got.size() >= stream.size() && !lines.empty() &&
               lines.back().find(",N,121") != std::string::npos;
      },
      10s));
  EXPECT_EQ(got, stream);
  const std::string last = gga_lines(streaming).back();
  EXPECT_NE(last.find(",440"), std::string::npos) << last;  // 44 deg N: Bend, Oregon
  EXPECT_NE(last.find(",W,1,12,"), std::string::npos) << last;
}

// RTKLIB's str2str as the NTRIP caster (ntripc), with Basic authentication: the base (the
// test's TCP server) -> str2str -> Aerie's client. str2str forwards to the clients it has when
// bytes come, so the base streams once Aerie's client was given the stream.
TEST_F(RtcmRelayTest, NtripClientOfRtklibStr2strCaster) {
  const std::string str2str = STR2STR;
  if (str2str.empty() || !std::filesystem::exists(str2str)) {
    GTEST_SKIP() << "str2str not found (apt-get install rtklib; deploy/install-deps.sh does)";
  }
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  std::uint16_t caster_port = 0;
  {
    asio::ip::tcp::acceptor probe(ex.io_context(), {asio::ip::make_address("127.0.0.1"), 0});
    caster_port = probe.local_endpoint().port();
  }
  RtcmRelay* relay_ptr = nullptr;
  TcpFeeder base(ex.io_context(), {stream}, true, 12);
  base.gate = [&] {
    return relay_ptr != nullptr && relay_ptr->health().source.state == RtcmSourceState::kConnected;
  };
  ChildProcess s2s({str2str, "-in", "tcpcli://127.0.0.1:" + std::to_string(base.port()), "-out",
                    "ntripc://rover:secret@:" + std::to_string(caster_port) + "/RTK"});
  RtcmRelay relay(
      bus, ex, relay_signer(),
      options_for("ntrip://rover:secret@127.0.0.1:" + std::to_string(caster_port) + "/RTK", rx));
  relay_ptr = &relay;
  const bool ok = run_until(
      ex, [&] { return got(192); }, 30s);
  s2s.signal(SIGINT);
  ASSERT_TRUE(ok) << "got " << rx.lcm.size() << " frames from str2str's caster; last error: "
                  << relay.health().source.last_error;
  expect_both_links(rx, frames_of(stream));
  EXPECT_EQ(relay.health().source.crc_errors, 0u);
}

}  // namespace
}  // namespace aerie::rtcm_test
