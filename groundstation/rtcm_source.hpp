// Where the RTK correction relay's RTCM 3 stream comes from, written as a URL:
//   tcp://IP:PORT            TCP client of the base receiver, RTKLIB str2str (tcpsvr) or a caster
//   udp://[IP]:PORT          datagrams received on a local port (IP defaults to 0.0.0.0)
//   serial:///dev/ttyUSB0[?baud=115200]   a serial device, raw 8N1 at the given baud rate
//   file://PATH[?rate=BYTES_PER_S][&loop=1]  a recorded stream replayed at `rate` [bytes/s]
//                                         (0 or unset: as fast as the relay can), once or looped
// IP addresses are numeric (IPv4 or IPv6): the relay never blocks on name resolution.
#pragma once

#include <array>
#include <boost/asio/ip/address.hpp>
#include <cstdint>
#include <string>
#include <string_view>

namespace aerie {

// The baud rates a serial source may use [bit/s].
inline constexpr std::array<int, 9> kRtcmSerialBauds = {4800,   9600,   19200,  38400, 57600,
                                                        115200, 230400, 460800, 921600};

struct RtcmSource {
  enum class Kind { kTcpClient, kUdpListen, kSerial, kFile };
  Kind kind = Kind::kTcpClient;
  std::string address;          // tcp: server address; udp: local address to bind
  std::uint16_t port = 0;       // tcp: server port; udp: local port (0: any)
  std::string path;             // serial device or file
  int baud = 115200;            // [bit/s] serial only, one of kRtcmSerialBauds
  double rate_bytes_per_s = 0;  // [bytes/s] file only; 0 = unthrottled
  bool loop = false;            // file only: start again at the end

  // @throws std::invalid_argument naming `url` and what is wrong with it.
  static RtcmSource parse(std::string_view url);
  // The source as a URL, for logs and the health view.
  std::string url() const;
  // `address` as an IP address. @throws std::invalid_argument naming the source when it is not
  // a numeric IP address.
  boost::asio::ip::address ip() const;
};

}  // namespace aerie
