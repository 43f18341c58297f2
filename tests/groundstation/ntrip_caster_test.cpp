// The relay's NTRIP caster: NTRIP 1 and 2 clients get every frame, a sourcetable at GET /,
// refusals for bad credentials and unknown mount points, a slow client dropped without holding
// the others back, and RTKLIB's str2str as the client writing what it got to a file.
#include "groundstation/ntrip_caster.hpp"

#include <signal.h>

#include <boost/asio/write.hpp>
#include <filesystem>
#include <fstream>

#include "groundstation/ntrip_protocol.hpp"
#include "protocol/child_process.hpp"
#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

// A client of the caster: sends `request`, keeps what comes (the answer as bytes, and the body
// through AnswerReader).
class Client {
 public:
  Client(asio::io_context& io, std::uint16_t port, std::string request, int rcvbuf = 0)
      : socket_(io), request_(std::move(request)) {
    socket_.open(asio::ip::tcp::v4());
    if (rcvbuf > 0) socket_.set_option(asio::socket_base::receive_buffer_size(rcvbuf));
    socket_.async_connect({asio::ip::make_address("127.0.0.1"), port},
                          [this](const boost::system::error_code& ec) {
                            if (ec) return;
                            asio::write(socket_, asio::buffer(request_));
                            if (reading) read();
                          });
  }
  bool reading = true;  // false: never reads (a stuck client)
  std::string raw;
  Bytes body;
  bool closed = false;
  ntrip::AnswerReader reader{
      [this](std::span<const std::uint8_t> b) { body.insert(body.end(), b.begin(), b.end()); }};

 private:
  void read() {
    socket_.async_read_some(
        asio::buffer(buf_), [this](const boost::system::error_code& ec, std::size_t n) {
          if (ec) {
            closed = true;
            return;
          }
          raw.append(buf_.data(), n);
          reader.feed(std::span(reinterpret_cast<const std::uint8_t*>(buf_.data()), n));
          read();
        });
  }
  asio::ip::tcp::socket socket_;
  std::string request_;
  std::array<char, 65536> buf_{};
};

std::string v1_request(const std::string& mount, const std::string& auth = "") {
  return "GET /" + mount + " HTTP/1.0\r\nUser-Agent: NTRIP test\r\n" +
         (auth.empty() ? "" : "Authorization: " + auth + "\r\n") + "\r\n";
}

struct CasterTest : Fixture {
  // The relay reading `stream` from a base (released once `clients` stream) and serving it.
  std::unique_ptr<TcpFeeder> base;
  std::unique_ptr<RtcmRelay> relay;
  std::size_t clients = 1;
  bool released = false;  // stays released when a client is dropped later
  void start(const Bytes& stream, const std::string& serve, std::size_t max_queued = 64 * 1024) {
    base = std::make_unique<TcpFeeder>(ex.io_context(), std::vector<Bytes>{stream}, true, 21);
    base->gate = [this] {
      released = released || (relay && relay->caster()->streaming_clients() >= clients);
      return released;
    };
    auto o = options_for("tcp://127.0.0.1:" + std::to_string(base->port()), rx);
    o.serve = NtripCasterOptions::parse(serve);
    o.serve->max_queued_bytes = max_queued;
    relay = std::make_unique<RtcmRelay>(bus, ex, relay_signer(), o);
  }
  std::uint16_t port() const { return relay->caster()->port(); }
};

TEST_F(CasterTest, NtripV1AndV2ClientsGetEveryFrame) {
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const Bytes frames = concat(frames_of(stream));
  clients = 2;
  start(stream, "ntrip://127.0.0.1:0/AERIE");
  Client v1(ex.io_context(), port(), v1_request("AERIE"));
  Client v2(ex.io_context(), port(), ntrip::request("127.0.0.1", port(), "AERIE", "", "", 2));
  ASSERT_TRUE(run_until(
      ex, [&] { return v1.body.size() >= frames.size() && v2.body.size() >= frames.size(); }, 20s));
  EXPECT_EQ(v1.raw.rfind("ICY 200 OK\r\n", 0), 0u);
  EXPECT_EQ(v1.body, frames);
  ASSERT_TRUE(v2.reader.head());
  EXPECT_TRUE(v2.reader.head()->chunked);
  EXPECT_EQ(v2.reader.head()->content_type, "gnss/data");
  EXPECT_NE(v2.raw.find("Ntrip-Version: Ntrip/2.0\r\n"), std::string::npos);
  EXPECT_EQ(v2.body, frames);
  // One chunk per frame: the first chunk is the first frame.
  const auto first = frames_of(stream).front();
  char size[16];
  std::snprintf(size, sizeof size, "%zX\r\n", first.size());
  EXPECT_NE(v2.raw.find("\r\n\r\n" + std::string(size)), std::string::npos);
  EXPECT_EQ(relay->caster()->stats().streams, 2u);
  EXPECT_EQ(relay->caster()->stats().frames, 192u);
  expect_both_links(rx, frames_of(stream));
}

TEST_F(CasterTest, SourcetableAndRefusals) {
  start(read_capture("standard_examples.rtcm3"), "ntrip://rover:pw@127.0.0.1:0/AERIE");
  Client table(ex.io_context(), port(), v1_request(""));
  Client unknown_v1(ex.io_context(), port(), v1_request("OTHER"));
  Client unknown_v2(ex.io_context(), port(),
                    ntrip::request("127.0.0.1", port(), "OTHER", "", "", 2));
  Client no_auth(ex.io_context(), port(), v1_request("AERIE"));
  Client bad_auth(ex.io_context(), port(), v1_request("AERIE", ntrip::basic_auth("rover", "x")));
  Client good(ex.io_context(), port(), v1_request("AERIE", ntrip::basic_auth("rover", "pw")));
  Client junk(ex.io_context(), port(), "\x16\x03\x01 not http\r\n\r\n");
  ASSERT_TRUE(run_until(
      ex,
      [&] {
        return table.closed && unknown_v1.closed && unknown_v2.closed && no_auth.closed &&
               bad_auth.closed && junk.closed && good.body.size() >= 66;
      },
      20s));
  EXPECT_EQ(table.raw.rfind("SOURCETABLE 200 OK\r\n", 0), 0u) << table.raw;
  EXPECT_NE(table.raw.find("\r\nSTR;AERIE;"), std::string::npos) << table.raw;
  EXPECT_NE(table.raw.find(";B;N;0;\r\nENDSOURCETABLE\r\n"), std::string::npos) << table.raw;
  EXPECT_EQ(unknown_v1.raw.rfind("SOURCETABLE 200 OK\r\n", 0), 0u) << unknown_v1.raw;
  EXPECT_EQ(unknown_v2.raw.rfind("HTTP/1.1 404 Not Found\r\n", 0), 0u) << unknown_v2.raw;
  EXPECT_EQ(no_auth.raw.rfind("HTTP/1.0 401 Unauthorized\r\n", 0), 0u) << no_auth.raw;
  EXPECT_EQ(bad_auth.raw.rfind("HTTP/1.0 401 Unauthorized\r\n", 0), 0u) << bad_auth.raw;
  EXPECT_EQ(junk.raw.rfind("HTTP/1.0 400 Bad Request\r\n", 0), 0u) << junk.raw;
  EXPECT_EQ(good.body, concat(frames_of(read_capture("standard_examples.rtcm3"))));
  EXPECT_EQ(relay->caster()->stats().refused, 4u);
  EXPECT_EQ(relay->caster()->stats().sourcetables, 2u);
}

TEST_F(CasterTest, SlowClientIsDroppedTheOthersGetEverything) {
  // 200 copies of the capture (6 MB), sent as fast as the base can: a client that never reads
  // (with a 4 kB receive window) falls more than 512 kB behind and is dropped; the client that
  // reads gets everything.
  const Bytes one = read_capture("bend_rtcm32.rtcm3");
  Bytes stream;
  for (int i = 0; i < 200; ++i) stream.insert(stream.end(), one.begin(), one.end());
  const auto all_frames = frames_of(stream);
  const Bytes frames = concat(all_frames);
  clients = 2;
  start(stream, "ntrip://127.0.0.1:0/AERIE", 512 * 1024);
  base->max_chunk = 16384;
  Client stuck(ex.io_context(), port(), v1_request("AERIE"), 4096);
  stuck.reading = false;
  Client fast(ex.io_context(), port(), v1_request("AERIE"));
  ASSERT_TRUE(run_until(
      ex, [&] { return fast.body.size() >= frames.size(); }, 90s))
      << fast.body.size() << " of " << frames.size();
  EXPECT_EQ(fast.body, frames);
  EXPECT_EQ(relay->caster()->stats().dropped_slow, 1u);
  EXPECT_EQ(relay->caster()->streaming_clients(), 1u);
  EXPECT_EQ(relay->health().lcm.frames, all_frames.size());
}

// RTKLIB's str2str as the NTRIP client of Aerie's caster, writing what it got to a file: the
// file holds exactly the capture's frames.
TEST_F(CasterTest, Str2strClientWritesTheFramesOfTheCapture) {
  const std::string str2str = STR2STR;
  if (str2str.empty() || !std::filesystem::exists(str2str)) {
    GTEST_SKIP() << "str2str not found (apt-get install rtklib; deploy/install-deps.sh does)";
  }
  const Bytes stream = read_capture("bend_rtcm32.rtcm3");
  const auto expected = frames_of(stream);
  const Bytes expected_bytes = concat(expected);
  start(stream, "ntrip://rtk:pass@127.0.0.1:0/AERIE");
  const auto out = std::filesystem::temp_directory_path() /
                   ("aerie-ntrip-str2str-" + std::to_string(::getpid()) + ".rtcm3");
  std::filesystem::remove(out);
  ChildProcess s2s({str2str, "-in",
                    "ntrip://rtk:pass@127.0.0.1:" + std::to_string(port()) + "/AERIE", "-out",
                    "file://" + out.string()});
  const auto size = [&] {
    std::error_code ec;
    const auto n = std::filesystem::file_size(out, ec);
    return ec ? 0u : static_cast<std::size_t>(n);
  };
  const bool ok = run_until(
      ex, [&] { return size() >= expected_bytes.size(); }, 30s);
  s2s.signal(SIGINT);
  s2s.wait_for(5s);
  ASSERT_TRUE(ok) << "str2str wrote " << size() << " of " << expected_bytes.size() << " bytes";
  std::ifstream in(out, std::ios::binary);
  const Bytes written{std::istreambuf_iterator<char>(in), {}};
  std::filesystem::remove(out);
  EXPECT_EQ(written, expected_bytes);
  EXPECT_EQ(frames_of(written), expected);
}

}  // namespace
}  // namespace aerie::rtcm_test
