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
//   - RtcmRelay: the real-time relay built on the core: its source (rtcm_source.hpp) read by one
//     RtcmTransport (tcp/udp/serial/file, rtcm_transport.hpp) on the RealtimeExecutor's
//     io_context, the UDP broadcast socket as the core's sink, reconnection and the stall
//     watchdog, and optionally an NTRIP caster serving every valid frame (ntrip_caster.hpp).
//
// A source that errs, closes or stays silent for `stall_timeout` is closed and opened again
// after a backoff (doubling from `backoff_initial` up to `backoff_max`, back to the initial
// value once a valid frame arrives). Everything runs on the executor's io_context: no threads,
// no blocking calls (a regular file is read in small pieces from timers).
//
// RtcmHealthPublisher puts the relay's health on the bus (rtcm_relay_health_t on
// channels::kRtcmHealth), so dashboards and the recorder see it.
#pragma once

#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "aerie_msgs/header_t.hpp"
#include "groundstation/ntrip_caster.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "groundstation/rtcm_source.hpp"
#include "groundstation/rtcm_transport.hpp"
#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/executor.hpp"
#include "protocol/realtime_executor.hpp"

namespace aerie {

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
  // Also serve every valid frame as an NTRIP caster (ntrip_caster.hpp); unset: none.
  std::optional<NtripCasterOptions> serve;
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
  //         udp:// listen port cannot be set up, or the caster of options.serve cannot listen. A
  //         TCP server that refuses or is not up yet, and every failure after the start (device
  //         gone, connection closed, stall), is logged and retried, never thrown.
  // Every frame is signed by `signer` (the ground station) and stamped with `stamps` (the
  // nodes' clock, e.g. simulated; `executor` when null). @pre bus, executor, signer and stamps
  // outlive the relay.
  RtcmRelay(Bus& bus, RealtimeExecutor& executor, const Signer& signer, RtcmRelayOptions options,
            const Executor* stamps = nullptr);
  ~RtcmRelay();
  RtcmRelay(const RtcmRelay&) = delete;
  RtcmRelay& operator=(const RtcmRelay&) = delete;

  // The core's counters, with this source's url, state, last error and reconnects.
  RtcmRelayHealth health() const;

  // The NTRIP caster of options.serve; null without one.
  const NtripCaster* caster() const { return caster_.get(); }

  // The local port of a udp:// source (useful when it was given as 0); 0 otherwise.
  std::uint16_t udp_port() const { return udp_in_port_; }

 private:
  void open();
  void on_connected();
  void on_bytes(std::span<const std::uint8_t> bytes);
  void on_finished();
  bool send_udp(std::span<const std::uint8_t> datagram);
  void fail(const std::string& reason);
  void close();
  void watchdog();

  RealtimeExecutor& executor_;
  RtcmRelayOptions options_;

  boost::asio::ip::udp::endpoint udp_out_endpoint_;
  boost::asio::ip::udp::socket udp_out_;
  std::unique_ptr<RtcmTransport> transport_;
  std::uint16_t udp_in_port_ = 0;
  std::unique_ptr<NtripCaster> caster_;

  RtcmRelayCore core_;

  RtcmSourceState state_ = RtcmSourceState::kConnecting;
  std::string last_error_;
  std::uint64_t opens_ = 0;
  Duration backoff_;
  Time last_rx_{};
  std::uint64_t udp_failures_ = 0;

  TimerHandle watchdog_timer_, reopen_timer_;
};

}  // namespace aerie
