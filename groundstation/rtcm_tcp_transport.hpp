// tcp://IP:PORT: the relay as a TCP client of the base receiver, RTKLIB str2str (tcpsvr) or a
// caster port. The connection is made asynchronously; a refused or closed connection is failed().
#pragma once

#include <array>
#include <boost/asio/ip/tcp.hpp>

#include "groundstation/rtcm_transport.hpp"

namespace aerie {

class RtcmTcpTransport : public RtcmTransport {
 public:
  // @throws std::invalid_argument when source.address is not a numeric IP address.
  RtcmTcpTransport(RealtimeExecutor& executor, const RtcmSource& source);
  ~RtcmTcpTransport() override { close(); }

  void open(RtcmTransportHandlers handlers) override;
  void close() override;

 private:
  void read();

  RealtimeExecutor& executor_;
  std::string url_;
  boost::asio::ip::tcp::endpoint endpoint_;
  boost::asio::ip::tcp::socket socket_;
  RtcmTransportHandlers handlers_;
  std::array<std::uint8_t, 65536> buffer_{};
  RtcmCompletionGuard guard_;
};

}  // namespace aerie
