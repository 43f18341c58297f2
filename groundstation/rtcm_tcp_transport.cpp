#include "groundstation/rtcm_tcp_transport.hpp"

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

RtcmTcpTransport::RtcmTcpTransport(RealtimeExecutor& executor, const RtcmSource& source)
    : executor_(executor),
      url_(source.url()),
      endpoint_(source.ip(), source.port),
      socket_(executor.io_context()) {}

void RtcmTcpTransport::open(RtcmTransportHandlers handlers) {
  handlers_ = std::move(handlers);
  socket_ = asio::ip::tcp::socket(executor_.io_context());
  socket_.async_connect(endpoint_, guard_.wrap([this](const error_code& ec) {
    if (ec) {
      const auto failed = handlers_.failed;
      close();
      failed("connect to " + url_ + ": " + ec.message());
      return;
    }
    error_code ignored;
    socket_.set_option(asio::ip::tcp::no_delay(true), ignored);
    handlers_.connected();
    read();
  }));
}

void RtcmTcpTransport::read() {
  socket_.async_read_some(
      asio::buffer(buffer_), guard_.wrap([this](const error_code& ec, std::size_t n) {
        if (ec) {
          const auto failed = handlers_.failed;
          close();
          failed(ec == asio::error::eof ? std::string("closed by the other end") : ec.message());
          return;
        }
        auto again = guard_.wrap([this] { read(); });
        handlers_.bytes(std::span(buffer_.data(), n));
        again();  // only when bytes() did not close the transport
      }));
}

void RtcmTcpTransport::close() {
  guard_.next();
  error_code ignored;
  if (socket_.is_open()) socket_.close(ignored);
}

}  // namespace aerie
