// The second RTK correction link on board: UDP datagrams from the ground station's relay (subnet
// broadcast on the WiFi, or a radio bridged to UDP), each the LCM encoding of one rtcm_t with
// link = LINK_UDP_BROADCAST. Decoded datagrams whose content passes check_message()
// (protocol/message_checks.hpp) go to `handler` (the agent's GroundLink::rtcm, which drops the
// copies the LCM link already brought). A datagram that does not decode or does not pass is
// counted and logged (rate-limited), never passed on.
//
// Real time only: it reads a socket on the io_context of the agent's real-time executor, and
// calls `handler` from that executor's thread.
#pragma once

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <string>

#include "aerie_msgs/rtcm_t.hpp"

namespace aerie::fleet {

struct RtcmUdpLinkStats {
  std::uint64_t datagrams = 0;    // received
  std::uint64_t passed = 0;       // decoded and handed on
  std::uint64_t undecodable = 0;  // not an rtcm_t
  std::uint64_t invalid = 0;      // an rtcm_t that check_message() refuses
};

class RtcmUdpLink {
 public:
  using Handler = std::function<void(const aerie_msgs::rtcm_t&)>;

  // Binds `address`:`port` (IPv4; 0.0.0.0 receives broadcasts; port 0 picks a free one) with
  // SO_REUSEADDR so several agents on one machine can share it. @pre io outlives the link.
  // @throws std::invalid_argument for an address that is not numeric IPv4;
  //         std::runtime_error naming address and port when the socket cannot be bound.
  RtcmUdpLink(boost::asio::io_context& io, const std::string& address, std::uint16_t port,
              Handler handler);
  ~RtcmUdpLink();
  RtcmUdpLink(const RtcmUdpLink&) = delete;
  RtcmUdpLink& operator=(const RtcmUdpLink&) = delete;

  std::uint16_t port() const { return port_; }
  const RtcmUdpLinkStats& stats() const { return stats_; }

 private:
  void receive();

  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint from_;
  std::array<std::uint8_t, 65536> buffer_{};
  Handler handler_;
  std::uint16_t port_ = 0;
  RtcmUdpLinkStats stats_;
};

}  // namespace aerie::fleet
