// RTK correction relay: reads the RTCM 3 byte stream of the base receiver, frames it, and sends
// every valid frame to the agents on two independent links at once:
//   - LCM: rtcm_t on channels::kRtcm with link = LINK_LCM, through the fleet Bus;
//   - the second link (UDP broadcast in real time): one datagram per frame whose payload is the
//     LCM encoding of the same rtcm_t (same header, same relay_seq) with link =
//     LINK_UDP_BROADCAST.
// Agents pass each relay_seq once (protocol/rtcm_dedup.hpp), so either link alone suffices.
//
// Two layers, one design:
//   - RtcmRelayCore: framing, sequencing, the two-link fan-out and the health counters. It runs
//     on any Executor (lockstep or real time), takes the source's bytes through feed(), and
//     hands the second link's datagrams to a pluggable sink (RtcmDatagramSink). No I/O of its
//     own: in a lockstep run the sink is a function that gives the datagram bytes to the
//     agents' second-link input, and the simulated base's bytes are fed in directly.
//   - RtcmRelay: the real-time relay built on the core: sources tcp/udp/serial/file on the
//     RealtimeExecutor's io_context, the UDP broadcast socket as the core's sink, reconnection
//     and the stall watchdog.
//
// A source that errs, closes or stays silent for `stall_timeout` is closed and opened again
// after a backoff (doubling from `backoff_initial` up to `backoff_max`, back to the initial
// value once a valid frame arrives). Everything runs on the executor's io_context: no threads,
// no blocking calls (a regular file is read in small pieces from timers).
//
// RtcmHealthPublisher puts the relay's health on the bus (rtcm_relay_health_t on
// channels::kRtcmHealth), so dashboards and the recorder see it.
#pragma once

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/rtcm3.hpp"

namespace aerie {

// Where the RTCM 3 stream comes from. Written as a URL:
//   tcp://IP:PORT            TCP client of the base receiver, RTKLIB str2str (tcpsvr) or a caster
//   udp://[IP]:PORT          datagrams received on a local port (IP defaults to 0.0.0.0)
//   serial:///dev/ttyUSB0[?baud=115200]   a serial device, raw 8N1 at the given baud rate
//   file://PATH[?rate=BYTES_PER_S][&loop=1]  a recorded stream replayed at `rate` [bytes/s]
//                                         (0 or unset: as fast as the relay can), once or looped
// IP addresses are numeric (IPv4 or IPv6): the relay never blocks on name resolution.
struct RtcmSource {
  enum class Kind { kTcpClient, kUdpListen, kSerial, kFile };
  Kind kind = Kind::kTcpClient;
  std::string address;          // tcp: server address; udp: local address to bind
  std::uint16_t port = 0;       // tcp: server port; udp: local port (0: any, see udp_port())
  std::string path;             // serial device or file
  int baud = 115200;            // [bit/s] serial only
  double rate_bytes_per_s = 0;  // [bytes/s] file only; 0 = unthrottled
  bool loop = false;            // file only: start again at the end

  // @throws std::invalid_argument naming `url` and what is wrong with it.
  static RtcmSource parse(std::string_view url);
  // The source as a URL, for logs and the health view.
  std::string url() const;
};

struct RtcmRelayOptions {
  RtcmSource source;
  // IPv4 address the UDP link sends to: the subnet's broadcast address (192.168.1.255) or
  // 255.255.255.255; a unicast address works too.
  std::string udp_address = "255.255.255.255";
  std::uint16_t udp_port = kRtcmUdpPort;
  bool udp_enabled = true;
  Duration stall_timeout = std::chrono::seconds(10);  // no bytes for this long: reconnect
  Duration backoff_initial = std::chrono::milliseconds(500);
  Duration backoff_max = std::chrono::seconds(10);
  Duration file_tick = std::chrono::milliseconds(10);  // file replay: one read per tick
  Duration rate_window = std::chrono::seconds(5);      // rates are averaged over this long
  std::int32_t sender = aerie_msgs::header_t::GROUND_STATION;
};

// The real-time relay: an RtcmRelayCore fed from the source of options.source, with a UDP socket
// sending to udp_address:udp_port as its second link (none when !udp_enabled).
class RtcmRelay {
 public:
  // Opens the UDP link and starts reading the source.
  // @throws std::invalid_argument naming the address when options.udp_address or the source's
  //         address is not a numeric IP address, or when a timeout/backoff option is not
  //         positive; std::runtime_error naming the path or address when the file or serial
  //         device cannot be opened (or is not a terminal), or the UDP link socket or the
  //         udp:// listen port cannot be set up. A TCP server that refuses or is not up yet, and
  //         every failure after the start (device gone, connection closed, stall), is logged
  //         and retried, never thrown.
  // @pre bus and executor outlive the relay.
  RtcmRelay(Bus& bus, RealtimeExecutor& executor, RtcmRelayOptions options);
  ~RtcmRelay();
  RtcmRelay(const RtcmRelay&) = delete;
  RtcmRelay& operator=(const RtcmRelay&) = delete;

  // The core's counters, with this source's url, state, last error and reconnects.
  RtcmRelayHealth health() const;

  // The local port of a udp:// source (useful when it was given as 0); 0 otherwise.
  std::uint16_t udp_port() const { return udp_in_port_; }

 private:
  void open();
  void open_tcp();
  void open_udp();
  void open_serial();
  void open_file();
  void read_stream();
  void read_datagram();
  void file_tick();
  void on_bytes(std::span<const std::uint8_t> bytes);
  bool send_udp(std::span<const std::uint8_t> datagram);
  void fail(const std::string& reason);
  void close();
  void watchdog();
  template <class Handler>
  auto guard(Handler h);

  RealtimeExecutor& executor_;
  RtcmRelayOptions options_;

  boost::asio::ip::tcp::endpoint tcp_endpoint_;
  boost::asio::ip::udp::endpoint udp_in_endpoint_;
  boost::asio::ip::udp::endpoint udp_out_endpoint_;
  boost::asio::ip::tcp::socket tcp_;
  boost::asio::ip::udp::socket udp_in_;
  boost::asio::ip::udp::socket udp_out_;
  boost::asio::posix::stream_descriptor serial_;
  int file_fd_ = -1;
  double file_carry_ = 0;  // [bytes] of the file rate not read yet (fraction of a byte)
  std::uint16_t udp_in_port_ = 0;

  RtcmRelayCore core_;
  std::array<std::uint8_t, 65536> buffer_{};

  RtcmSourceState state_ = RtcmSourceState::kConnecting;
  std::string last_error_;
  std::uint64_t generation_ = 0;  // bumped on close: completions of an older source are ignored
  std::uint64_t opens_ = 0;
  Duration backoff_;
  Time last_rx_{};
  std::uint64_t udp_failures_ = 0;

  TimerHandle watchdog_timer_, reopen_timer_, file_timer_;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

}  // namespace aerie
