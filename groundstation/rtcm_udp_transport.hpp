// udp://[IP]:PORT: RTCM datagrams received on a local port (port 0: any free port, see
// local_port()). Bound synchronously within open(), so a port that cannot be bound fails at once.
#pragma once

#include <array>
#include <boost/asio/ip/udp.hpp>

#include "groundstation/rtcm_transport.hpp"

namespace aerie {

class RtcmUdpTransport : public RtcmTransport {
 public:
  // @throws std::invalid_argument when source.address is not a numeric IP address.
  RtcmUdpTransport(RealtimeExecutor& executor, const RtcmSource& source);
  ~RtcmUdpTransport() override { close(); }

  void open(RtcmTransportHandlers handlers) override;
  void close() override;
  std::uint16_t local_port() const override { return local_port_; }

 private:
  void receive();
  void fail(const std::string& reason);

  std::string url_;
  boost::asio::ip::udp::endpoint endpoint_;
  boost::asio::ip::udp::socket socket_;
  std::uint16_t local_port_ = 0;
  RtcmTransportHandlers handlers_;
  std::array<std::uint8_t, 65536> buffer_{};
  RtcmCompletionGuard guard_;
};

}  // namespace aerie
