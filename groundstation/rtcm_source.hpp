// Where the RTK correction relay's RTCM 3 stream comes from, written as a URL:
//   tcp://IP:PORT            TCP client of the base receiver, RTKLIB str2str (tcpsvr) or a caster
//   udp://[IP]:PORT          datagrams received on a local port (IP defaults to 0.0.0.0)
//   serial:///dev/ttyUSB0[?baud=115200]   a serial device, raw 8N1 at the given baud rate
//   file://PATH[?rate=BYTES_PER_S][&loop=1]  a recorded stream replayed at `rate` [bytes/s]
//                                         (0 or unset: as fast as the relay can), once or looped
//   ntrip://[USER[:PASSWORD]@]HOST:PORT/MOUNT[?version=1|2][&gga=LAT,LON,HEIGHT]
//                            NTRIP client of a caster's mount point (rtcm_ntrip_transport.hpp);
//                            version: the request sent (2, the default: HTTP/1.1; the answer
//                            may be either); gga: the position [deg, deg, m above the WGS84
//                            ellipsoid] sent to the caster every 10 s until the stream's own
//                            1005/1006 gives the base's (VRS mount points need one)
// IP addresses are numeric (IPv4 or IPv6): the relay never blocks on name resolution. An NTRIP
// caster's HOST may be a name (casters are named services): it is resolved asynchronously.
// User and password are %-decoded; url() never shows the password.
#pragma once

#include <array>
#include <boost/asio/ip/address.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "protocol/geodesy.hpp"

namespace aerie {

// The baud rates a serial source may use [bit/s].
inline constexpr std::array<int, 9> kRtcmSerialBauds = {4800,   9600,   19200,  38400, 57600,
                                                        115200, 230400, 460800, 921600};

// The parts of an NTRIP URL after "ntrip://": [USER[:PASSWORD]@][HOST]:PORT[/MOUNT] (user and
// password %-decoded; HOST may be empty, MOUNT may be empty or absent).
struct NtripUrl {
  std::string user, password, host, mount;
  std::uint16_t port = 0;
};
// @throws std::invalid_argument naming `url` (the whole URL, for the message) and what is wrong.
NtripUrl parse_ntrip_url(std::string_view url, std::string_view after_scheme);

struct RtcmSource {
  enum class Kind { kTcpClient, kUdpListen, kSerial, kFile, kNtrip };
  Kind kind = Kind::kTcpClient;
  std::string address;     // tcp: server address; udp: local address to bind; ntrip: caster host
  std::uint16_t port = 0;  // tcp, ntrip: server port; udp: local port (0: any)
  std::string path;        // serial device or file
  int baud = 115200;       // [bit/s] serial only, one of kRtcmSerialBauds
  double rate_bytes_per_s = 0;  // [bytes/s] file only; 0 = unthrottled
  bool loop = false;            // file only: start again at the end
  // ntrip only:
  std::string user, password;            // Basic authentication; none when user is empty
  std::string mount;                     // the mount point, without the leading '/'
  int ntrip_version = 2;                 // the request sent: 1 (HTTP/1.0, NTRIP 1) or 2 (HTTP/1.1)
  std::optional<Geodetic> gga_position;  // sent as GGA until the stream gives the base's

  // @throws std::invalid_argument naming `url` and what is wrong with it.
  static RtcmSource parse(std::string_view url);
  // The source as a URL, for logs and the health view (an NTRIP password as '***').
  std::string url() const;
  // `address` as an IP address. @throws std::invalid_argument naming the source when it is not
  // a numeric IP address.
  boost::asio::ip::address ip() const;
};

}  // namespace aerie
