// Sourcetables: parsed from a caster's text, fetched from Aerie's own caster and from RTKLIB's
// str2str, and the errors of a bad URL or a caster that is not there.
#include "groundstation/ntrip_sourcetable.hpp"

#include <signal.h>

#include <atomic>
#include <filesystem>
#include <optional>
#include <thread>

#include "groundstation/ntrip_caster.hpp"
#include "protocol/child_process.hpp"
#include "tests/groundstation/rtcm_relay_fixture.hpp"

namespace aerie::rtcm_test {
namespace {

using ntrip::Sourcetable;

TEST(NtripSourcetable, ParsesStrLinesAndKeepsTheRest) {
  const std::string text =
      "CAS;caster.example;2101;Example;BKG;0;DEU;50.12;8.69;0.0.0.0;0;http://x\r\n"
      "NET;EXAMPLE;BKG;B;N;http://x;http://y;mail;none\r\n"
      "STR;FFMJ00DEU0;Frankfurt;RTCM 3.3;1004(1),1006(10);2;GPS+GLO;EUREF;DEU;50.09;8.66;0;0;"
      "sNTRIP;none;B;N;5600;\r\n"
      "STR;VRS_RTCM3;Network RTK;RTCM 3.2;1004(1),1012(1);2;GPS;NET;DEU;51.00;10.00;1;1;"
      "GNSMART;none;B;Y;9600;\r\n"
      "STR;BARE;\n"
      "ENDSOURCETABLE\r\n"
      "STR;AFTER;the;end\r\n";
  const Sourcetable t = ntrip::parse_sourcetable(text);
  ASSERT_EQ(t.streams.size(), 3u);
  EXPECT_EQ(t.streams[0].mount, "FFMJ00DEU0");
  EXPECT_EQ(t.streams[0].format, "RTCM 3.3");
  EXPECT_EQ(t.streams[0].format_details, "1004(1),1006(10)");
  EXPECT_DOUBLE_EQ(t.streams[0].latitude_deg, 50.09);
  EXPECT_DOUBLE_EQ(t.streams[0].longitude_deg, 8.66);
  EXPECT_FALSE(t.streams[0].nmea);
  EXPECT_EQ(t.streams[0].authentication, "B");
  EXPECT_TRUE(t.streams[1].nmea);
  EXPECT_EQ(t.streams[2].mount, "BARE");
  EXPECT_EQ(t.other.size(), 2u);
  try {
    ntrip::parse_sourcetable("STR;A;;;;;;;;north;8;0\r\n");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "sourcetable line 1: latitude 'north' is not a number");
  }
  EXPECT_THROW(ntrip::parse_sourcetable("CAS;x\r\nSTR;;x\r\n"), std::invalid_argument);
}

// Fetches on a thread while the caster runs on the test's executor.
Sourcetable fetch_while(RealtimeExecutor& ex, const std::string& url) {
  std::optional<Sourcetable> t;
  std::string error;
  std::thread th([&] {
    try {
      t = ntrip::fetch_sourcetable(url, std::chrono::milliseconds(10000));
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  std::atomic<bool> done{false};
  auto watch = ex.every(2ms, [&] {
    if (done) ex.stop();
  });
  std::thread joiner([&] {
    th.join();
    done = true;
  });
  ex.run_for(15s);
  joiner.join();
  if (!t) throw std::runtime_error(error);
  return *t;
}

TEST_F(RtcmRelayTest, FetchesTheSourcetableOfAeriesCaster) {
  NtripCasterOptions o = NtripCasterOptions::parse("ntrip://127.0.0.1:0/AERIE");
  NtripCaster caster(ex, o);
  for (const auto& f : frames_of(read_capture("standard_examples.rtcm3"))) caster.send(f);
  const Sourcetable t = fetch_while(ex, "ntrip://127.0.0.1:" + std::to_string(caster.port()));
  ASSERT_EQ(t.streams.size(), 1u);
  EXPECT_EQ(t.streams[0].mount, "AERIE");
  EXPECT_EQ(t.streams[0].format, "RTCM 3");
  EXPECT_NEAR(t.streams[0].latitude_deg, 38.80, 0.006);  // the 1005 it relayed
  EXPECT_NEAR(t.streams[0].longitude_deg, -77.06, 0.006);
  EXPECT_EQ(t.streams[0].authentication, "N");
}

TEST_F(RtcmRelayTest, FetchesTheSourcetableOfRtklibStr2str) {
  const std::string str2str = STR2STR;
  if (str2str.empty() || !std::filesystem::exists(str2str)) {
    GTEST_SKIP() << "str2str not found (apt-get install rtklib; deploy/install-deps.sh does)";
  }
  std::uint16_t port = 0;
  {
    asio::ip::tcp::acceptor probe(ex.io_context(), {asio::ip::make_address("127.0.0.1"), 0});
    port = probe.local_endpoint().port();
  }
  TcpFeeder base(ex.io_context(), {}, true, 1);
  ChildProcess s2s({str2str, "-in", "tcpcli://127.0.0.1:" + std::to_string(base.port()), "-out",
                    "ntripc://:" + std::to_string(port) + "/RTKLIB"});
  // str2str listens a moment after it starts: the first tries may be refused.
  std::optional<Sourcetable> t;
  std::string last;
  for (int attempt = 0; attempt < 50 && !t; ++attempt) {
    try {
      t = fetch_while(ex, "ntrip://127.0.0.1:" + std::to_string(port));
    } catch (const std::runtime_error& e) {
      last = e.what();
      run_until(
          ex, [] { return false; }, 100ms);
    }
  }
  s2s.signal(SIGINT);
  ASSERT_TRUE(t) << last;
  ASSERT_EQ(t->streams.size(), 1u);
  EXPECT_EQ(t->streams[0].mount, "RTKLIB");
}

TEST(NtripSourcetable, BadUrlsAndAbsentCastersAreNamed) {
  const auto message = [](const std::string& url) {
    try {
      ntrip::fetch_sourcetable(url, std::chrono::milliseconds(2000));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THROW(ntrip::fetch_sourcetable("http://x:2101", 1s), std::invalid_argument);
  EXPECT_THROW(ntrip::fetch_sourcetable("ntrip://127.0.0.1:2101/MOUNT", 1s), std::invalid_argument);
  EXPECT_THROW(ntrip::fetch_sourcetable("ntrip://127.0.0.1", 1s), std::invalid_argument);
  std::uint16_t port = 0;
  {
    asio::io_context io;
    asio::ip::tcp::acceptor probe(io, {asio::ip::make_address("127.0.0.1"), 0});
    port = probe.local_endpoint().port();
  }
  const std::string refused = message("ntrip://127.0.0.1:" + std::to_string(port));
  EXPECT_NE(refused.find("caster 127.0.0.1:" + std::to_string(port) + ": cannot connect"),
            std::string::npos)
      << refused;
}

}  // namespace
}  // namespace aerie::rtcm_test
