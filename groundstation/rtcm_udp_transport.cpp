#include "groundstation/rtcm_udp_transport.hpp"

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

RtcmUdpTransport::RtcmUdpTransport(RealtimeExecutor& executor, const RtcmSource& source)
    : url_(source.url()), endpoint_(source.ip(), source.port), socket_(executor.io_context()) {}

void RtcmUdpTransport::fail(const std::string& reason) {
  const auto failed = handlers_.failed;
  close();
  failed(reason);
}

void RtcmUdpTransport::open(RtcmTransportHandlers handlers) {
  handlers_ = std::move(handlers);
  error_code ec;
  socket_.open(endpoint_.protocol(), ec);
  if (!ec) socket_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) socket_.bind(endpoint_, ec);
  if (ec) {
    fail("cannot listen on " + url_ + ": " + ec.message());
    return;
  }
  local_port_ = socket_.local_endpoint(ec).port();
  handlers_.connected();
  receive();
}

void RtcmUdpTransport::receive() {
  socket_.async_receive(asio::buffer(buffer_),
                        guard_.wrap([this](const error_code& ec, std::size_t n) {
                          if (ec) {
                            fail("receive on " + url_ + ": " + ec.message());
                            return;
                          }
                          auto again = guard_.wrap([this] { receive(); });
                          handlers_.bytes(std::span(buffer_.data(), n));
                          again();  // only when bytes() did not close the transport
                        }));
}

void RtcmUdpTransport::close() {
  guard_.next();
  error_code ignored;
  if (socket_.is_open()) socket_.close(ignored);
}

}  // namespace aerie
