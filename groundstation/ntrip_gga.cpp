#include "groundstation/ntrip_gga.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "protocol/rtcm3.hpp"

namespace aerie::ntrip {
namespace {

// Bits [pos, pos + len) of `data`, most significant first.
std::uint64_t bits(std::span<const std::uint8_t> data, std::size_t pos, std::size_t len) {
  std::uint64_t v = 0;
  for (std::size_t i = pos; i < pos + len; ++i) {
    v = (v << 1) | ((data[i / 8] >> (7 - i % 8)) & 1u);
  }
  return v;
}

std::int64_t signed_bits(std::span<const std::uint8_t> data, std::size_t pos, std::size_t len) {
  const std::uint64_t v = bits(data, pos, len);
  const std::uint64_t sign = std::uint64_t{1} << (len - 1);
  return static_cast<std::int64_t>(v ^ sign) - static_cast<std::int64_t>(sign);
}

}  // namespace

std::optional<Geodetic> station_position(std::span<const std::uint8_t> frame) {
  const auto type = rtcm3::message_type(frame);
  if (!type || (*type != 1005 && *type != 1006)) return std::nullopt;
  const auto p = rtcm3::payload_of(frame);
  // type 12, station 12, ITRF year 6, 4 indicator bits, X 38, 2 bits, Y 38, 2 bits, Z 38.
  if (p.size() < 19) return std::nullopt;
  const double x = static_cast<double>(signed_bits(p, 34, 38)) * 1e-4;
  const double y = static_cast<double>(signed_bits(p, 74, 38)) * 1e-4;
  const double z = static_cast<double>(signed_bits(p, 114, 38)) * 1e-4;
  if (std::hypot(x, y, z) < 6.0e6) return std::nullopt;  // not on the Earth's surface: no fix
  Geodetic g;
  GeographicLib::Geocentric::WGS84().Reverse(x, y, z, g.latitude_deg, g.longitude_deg, g.height_m);
  return g;
}

std::string gga_sentence(const Geodetic& position, std::chrono::system_clock::time_point utc) {
  const std::time_t t = std::chrono::system_clock::to_time_t(utc);
  std::tm tm{};
  gmtime_r(&t, &tm);
  const auto cs =
      std::chrono::duration_cast<std::chrono::milliseconds>(utc.time_since_epoch()).count() % 1000 /
      10;
  const double lat = std::abs(position.latitude_deg);
  const double lon = std::abs(position.longitude_deg);
  const int lat_d = static_cast<int>(lat);
  const int lon_d = static_cast<int>(lon);
  char body[160];
  std::snprintf(body, sizeof body,
                "GPGGA,%02d%02d%02d.%02d,%02d%08.5f,%c,%03d%08.5f,%c,1,12,1.0,%.3f,M,0.000,M,,",
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(cs), lat_d, (lat - lat_d) * 60,
                position.latitude_deg < 0 ? 'S' : 'N', lon_d, (lon - lon_d) * 60,
                position.longitude_deg < 0 ? 'W' : 'E', position.height_m);
  unsigned char sum = 0;
  for (const char* c = body; *c != '\0'; ++c) sum ^= static_cast<unsigned char>(*c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", sum);
  std::string sentence(1, '$');
  sentence += body;
  sentence += tail;
  return sentence;
}

}  // namespace aerie::ntrip
