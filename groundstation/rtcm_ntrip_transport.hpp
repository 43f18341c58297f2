// ntrip://[USER[:PASSWORD]@]HOST:PORT/MOUNT: the relay as an NTRIP client of a caster's mount
// point (NTRIP 1 or 2; ntrip_protocol.hpp). Asynchronous all through, on the executor's
// io_context: the host is resolved (a name or a numeric address), connected to, sent the GET
// for the mount point with Basic authentication, and its answer read:
//   - a stream (ICY 200 OK, or HTTP 200 gnss/data, chunked or not): connected(), then the
//     stream's bytes, de-chunked, as they come;
//   - anything else is failed() with a reason naming the caster, the mount point and what is
//     wrong: 401 (the credentials), 404 or a sourcetable (an unknown mount point), another
//     status, or bytes that are not an NTRIP answer.
// While connected, a GGA sentence (ntrip_gga.hpp) goes to the caster at once and every
// `gga_period`: the base's position from the stream's last 1005/1006, else source.gga_position;
// none while neither is known. The relay owns reconnection and the stall watchdog.
#pragma once

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <memory>
#include <optional>

#include "groundstation/ntrip_protocol.hpp"
#include "groundstation/rtcm_transport.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/rtcm3.hpp"

namespace aerie {

class RtcmNtripTransport : public RtcmTransport {
 public:
  // @pre source.kind == kNtrip; executor outlives the transport.
  RtcmNtripTransport(RealtimeExecutor& executor, const RtcmSource& source,
                     Duration gga_period = std::chrono::seconds(10));
  ~RtcmNtripTransport() override { close(); }

  void open(RtcmTransportHandlers handlers) override;
  void close() override;

 private:
  void fail(const std::string& reason);
  void read();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void on_body(std::span<const std::uint8_t> bytes);
  // Decides on the answer's head once it is known; false when the transport was failed.
  bool accept_head();
  void send_gga();

  RealtimeExecutor& executor_;
  RtcmSource source_;
  std::string name_;  // "caster HOST:PORT mount point 'MOUNT'"
  Duration gga_period_;
  boost::asio::ip::tcp::resolver resolver_;
  boost::asio::ip::tcp::socket socket_;
  RtcmTransportHandlers handlers_;
  std::unique_ptr<ntrip::AnswerReader> reader_;
  std::string request_;
  bool open_ = false;
  bool streaming_ = false;
  rtcm3::Framer framer_;  // to find the base's 1005/1006 in the stream
  std::optional<Geodetic> base_;
  TimerHandle gga_timer_;
  std::array<std::uint8_t, 16384> buffer_{};
  RtcmCompletionGuard guard_;
};

}  // namespace aerie
