// serial://DEVICE?baud=N: a serial device in raw mode (termios: 8N1, no flow control, VMIN 1),
// read asynchronously. Opened synchronously within open(): a missing device, or one that is not
// a terminal, fails at once.
#pragma once

#include <array>
#include <boost/asio/posix/stream_descriptor.hpp>

#include "groundstation/rtcm_transport.hpp"

namespace aerie {

class RtcmSerialTransport : public RtcmTransport {
 public:
  // @throws std::runtime_error naming the device when it is not readable.
  RtcmSerialTransport(RealtimeExecutor& executor, const RtcmSource& source);
  ~RtcmSerialTransport() override { close(); }

  void open(RtcmTransportHandlers handlers) override;
  void close() override;

 private:
  void read();
  void fail(const std::string& reason);

  std::string path_;
  int baud_;
  boost::asio::posix::stream_descriptor device_;
  RtcmTransportHandlers handlers_;
  std::array<std::uint8_t, 65536> buffer_{};
  RtcmCompletionGuard guard_;
};

}  // namespace aerie
