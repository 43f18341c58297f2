// The simulated base receiver's RTCM 3 stream: framing and CRC through protocol/rtcm3, the 1005
// bit layout decoded back to the configured ARP, the MSM7 observation headers, the data rate,
// gpsd's gpsdecode on the stream, and the TCP server on 127.0.0.1.
#include "sim/rtcm_base.hpp"

#include <gtest/gtest.h>

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/read.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "protocol/lockstep_executor.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/rtcm3.hpp"

namespace aerie::sim {
namespace {

const Geodetic kArp{24.4670, 54.6029, 2.0};

std::vector<std::uint8_t> stream_of(double seconds, std::map<int, int>* counts = nullptr) {
  LockstepExecutor ex;
  RtcmBase base(kArp, 17, 5, 1, 3);
  std::vector<std::uint8_t> bytes;
  base.on_frame([&](std::span<const std::uint8_t> f) {
    bytes.insert(bytes.end(), f.begin(), f.end());
    if (counts) ++(*counts)[*rtcm3::message_type(f)];
  });
  base.start(ex);
  ex.run_for(from_seconds(seconds));
  return bytes;
}

TEST(SimRtcmBase, FramesPassTheFramerWithoutCrcErrors) {
  std::map<int, int> sent;
  const auto bytes = stream_of(59.5, &sent);
  EXPECT_EQ(sent[1005], 12);
  EXPECT_EQ(sent[1077], 60);
  EXPECT_EQ(sent[1087], 60);
  EXPECT_EQ(sent[1097], 60);
  rtcm3::Framer framer;
  std::map<int, int> got;
  framer.feed(bytes, [&](std::span<const std::uint8_t> f) { ++got[*rtcm3::message_type(f)]; });
  EXPECT_EQ(got, sent);
  EXPECT_EQ(framer.stats().crc_errors, 0u);
  EXPECT_EQ(framer.stats().skipped_bytes, 0u);
  const double rate = static_cast<double>(bytes.size()) / 60;
  EXPECT_GT(rate, 400);  // MBZIRC.md: a base sends roughly 0.4-1.2 kB/s
  EXPECT_LT(rate, 1200);
  std::printf("base stream: %.0f bytes/s\n", rate);
}

TEST(SimRtcmBase, Message1005DecodesToTheConfiguredArp) {
  const Eigen::Vector3d ecef = to_ecef(kArp);
  EXPECT_NEAR(ecef.norm(), 6.3755e6, 5e3);  // WGS84 radius at 24.5 deg
  const auto payload = rtcm1005_payload(17, ecef);
  ASSERT_EQ(payload.size(), 19u);  // 152 bits
  EXPECT_EQ(get_bits(payload, 0, 12), 1005u);
  EXPECT_EQ(get_bits(payload, 12, 12), 17u);
  EXPECT_EQ(get_bits(payload, 24, 6), 0u);  // ITRF year
  EXPECT_EQ(get_bits(payload, 30, 3), 7u);  // GPS, GLONASS, Galileo
  EXPECT_EQ(get_bits(payload, 33, 1), 0u);  // reference station
  const double x = static_cast<double>(get_signed_bits(payload, 34, 38)) * 1e-4;
  const double y = static_cast<double>(get_signed_bits(payload, 74, 38)) * 1e-4;
  const double z = static_cast<double>(get_signed_bits(payload, 114, 38)) * 1e-4;
  EXPECT_NEAR(x, ecef.x(), 1e-4);
  EXPECT_NEAR(y, ecef.y(), 1e-4);
  EXPECT_NEAR(z, ecef.z(), 1e-4);
}

TEST(SimRtcmBase, EcefSignsMatchTheLocation) {
  const Eigen::Vector3d e = to_ecef(kArp);
  EXPECT_GT(e.x(), 0);
  EXPECT_GT(e.y(), 0);
  EXPECT_GT(e.z(), 0);
  EXPECT_NEAR(std::atan2(e.y(), e.x()) * 180 / M_PI, kArp.longitude_deg, 1e-9);
}

TEST(SimRtcmBase, Msm7HeadersArePlausible) {
  LockstepExecutor ex(from_utime(1'765'000'000'000'000));
  RtcmBase base(kArp, 17, 5, 1, 3);
  const auto frames = base.epoch(ex.now(), true);
  ASSERT_EQ(frames.size(), 4u);
  const int types[] = {1005, 1077, 1087, 1097};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(rtcm3::message_type(frames[i]), types[i]);
    const auto p = rtcm3::payload_of(frames[i]);
    if (i == 0) continue;
    EXPECT_EQ(get_bits(p, 12, 12), 17u);
    EXPECT_EQ(get_bits(p, 54, 1), i < 3 ? 1u : 0u);  // multiple message bit: last is 0
    const std::uint64_t sats = get_bits(p, 73, 64);
    const auto nsat = static_cast<std::size_t>(__builtin_popcountll(sats));
    const auto nsig = static_cast<std::size_t>(__builtin_popcountll(get_bits(p, 137, 32)));
    EXPECT_GE(nsat, 7u);
    EXPECT_EQ(nsig, 2u);
    const std::size_t bits = 169 + nsat * nsig + nsat * 36 + nsat * nsig * 80;
    EXPECT_EQ(p.size(), (bits + 7) / 8);
    if (types[i] == 1077) {
      // GPS time of week [ms] of the epoch.
      const double gps = 1'765'000'000.0 - 315964800.0 + 18;
      EXPECT_EQ(get_bits(p, 24, 30), static_cast<std::uint64_t>(std::fmod(gps, 604800) * 1000));
    }
  }
}

TEST(SimRtcmBase, GpsdecodeReadsTheStreamWithoutErrors) {
  const char* candidates[] = {"/usr/bin/gpsdecode", "/usr/local/bin/gpsdecode"};
  std::string tool;
  for (const char* c : candidates)
    if (std::filesystem::exists(c)) tool = c;
  if (tool.empty()) GTEST_SKIP() << "gpsdecode (gpsd-clients) not installed";
  const auto bytes = stream_of(20.5);
  const auto dir = std::filesystem::temp_directory_path();
  const auto in = dir / ("aerie_rtcm_" + std::to_string(::getpid()) + ".bin");
  const auto out = dir / ("aerie_rtcm_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream f(in, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  }
  const std::string cmd = tool + " < " + in.string() + " > " + out.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream f(out);
  std::string line;
  std::map<int, int> types;
  const Eigen::Vector3d ecef = to_ecef(kArp);
  while (std::getline(f, line)) {
    EXPECT_EQ(line.find("rror"), std::string::npos) << line;
    EXPECT_NE(line.find("\"class\":\"RTCM3\""), std::string::npos) << line;
    const auto t = line.find("\"type\":");
    ASSERT_NE(t, std::string::npos) << line;
    const int type = std::stoi(line.substr(t + 7));
    ++types[type];
    if (type == 1005) {
      for (auto [key, v] :
           {std::pair{"\"x\":", ecef.x()}, {"\"y\":", ecef.y()}, {"\"z\":", ecef.z()}}) {
        const auto k = line.find(key);
        ASSERT_NE(k, std::string::npos) << line;
        EXPECT_NEAR(std::stod(line.substr(k + 4)), v, 1e-3) << line;
      }
    }
  }
  std::filesystem::remove(in);
  std::filesystem::remove(out);
  EXPECT_EQ(types[1005], 5);
  EXPECT_EQ(types[1077], 21);
  EXPECT_EQ(types[1087], 21);
  EXPECT_EQ(types[1097], 21);
}

TEST(SimRtcmBase, TcpServerOnLoopbackServesTheStream) {
  RealtimeExecutor ex;
  RtcmTcpServer server(ex.io_context(), 0);
  ASSERT_NE(server.port(), 0);
  RtcmBase base(kArp, 17, 1, 0.2, 3);
  base.on_frame([&](std::span<const std::uint8_t> f) { server.send(f); });
  namespace asio = boost::asio;
  asio::ip::tcp::socket client(ex.io_context());
  client.connect({asio::ip::make_address_v4("127.0.0.1"), server.port()});
  std::array<std::uint8_t, 4096> buf{};
  rtcm3::Framer framer;
  std::map<int, int> got;
  std::function<void()> read = [&] {
    client.async_read_some(
        asio::buffer(buf), [&](const boost::system::error_code& ec, std::size_t n) {
          if (ec) return;
          framer.feed(std::span(buf.data(), n),
                      [&](std::span<const std::uint8_t> f) { ++got[*rtcm3::message_type(f)]; });
          read();
        });
  };
  read();
  // Start once the server has accepted the client.
  bool started = false;
  auto poll = ex.every(std::chrono::milliseconds(10), [&] {
    if (server.clients() > 0 && !started) {
      started = true;
      base.start(ex);
    }
  });
  ex.run_for(std::chrono::milliseconds(1500));
  EXPECT_GE(got[1005], 1);
  EXPECT_GE(got[1077], 5);
  EXPECT_EQ(framer.stats().crc_errors, 0u);
  EXPECT_EQ(framer.stats().skipped_bytes, 0u);
}

}  // namespace
}  // namespace aerie::sim
