#include "groundstation/rtcm_ntrip_transport.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/write.hpp>
#include <chrono>

#include "groundstation/ntrip_gga.hpp"

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

RtcmNtripTransport::RtcmNtripTransport(RealtimeExecutor& executor, const RtcmSource& source,
                                       Duration gga_period)
    : executor_(executor),
      source_(source),
      gga_period_(gga_period),
      resolver_(executor.io_context()),
      socket_(executor.io_context()) {
  const bool v6 = source_.address.find(':') != std::string::npos;
  name_ = "caster " + (v6 ? "[" + source_.address + "]" : source_.address) + ":" +
          std::to_string(source_.port) + " mount point '" + source_.mount + "'";
  request_ = ntrip::request(source_.address, source_.port, source_.mount, source_.user,
                            source_.password, source_.ntrip_version);
}

void RtcmNtripTransport::open(RtcmTransportHandlers handlers) {
  handlers_ = std::move(handlers);
  open_ = true;
  streaming_ = false;
  framer_.discard_pending();
  reader_ = std::make_unique<ntrip::AnswerReader>(
      [this](std::span<const std::uint8_t> b) { on_body(b); });
  socket_ = asio::ip::tcp::socket(executor_.io_context());
  resolver_.async_resolve(
      source_.address, std::to_string(source_.port), asio::ip::tcp::resolver::numeric_service,
      guard_.wrap([this](const error_code& ec, const asio::ip::tcp::resolver::results_type& r) {
        if (ec) {
          fail("cannot resolve " + source_.address + ": " + ec.message());
          return;
        }
        asio::async_connect(socket_, r, guard_.wrap([this](const error_code& cec, const auto&) {
          if (cec) {
            fail("connect to " + name_ + ": " + cec.message());
            return;
          }
          error_code ignored;
          socket_.set_option(asio::ip::tcp::no_delay(true), ignored);
          asio::async_write(socket_, asio::buffer(request_),
                            guard_.wrap([this](const error_code& wec, std::size_t) {
                              if (wec) fail("request to " + name_ + ": " + wec.message());
                            }));
          read();
        }));
      }));
}

void RtcmNtripTransport::read() {
  socket_.async_read_some(
      asio::buffer(buffer_),
      guard_.wrap([this](const error_code& ec, std::size_t n) { on_read(ec, n); }));
}

void RtcmNtripTransport::on_read(const boost::system::error_code& ec, std::size_t n) {
  try {
    if (ec) {
      if (ec != asio::error::eof) {
        fail(name_ + ": " + ec.message());
        return;
      }
      if (!streaming_) reader_->finish();  // a stream just ends; an answer before it must be whole
      if (accept_head()) fail(name_ + ": closed by the caster");
      return;
    }
    auto again = guard_.wrap([this] { read(); });
    reader_->feed(std::span(buffer_.data(), n));
    if (!open_ || !accept_head()) return;
    again();  // only when nothing closed the transport
  } catch (const std::runtime_error& e) {
    fail(name_ + ": " + e.what());
  }
}

bool RtcmNtripTransport::accept_head() {
  if (!open_) return false;
  if (streaming_ || !reader_->head()) return true;
  const ntrip::AnswerHead& h = *reader_->head();
  if (h.is_stream()) {
    streaming_ = true;
    handlers_.connected();
    if (!open_) return false;
    send_gga();
    gga_timer_ = executor_.every(gga_period_, [this] { send_gga(); });
    return true;
  }
  if (h.is_sourcetable()) {
    fail(name_ + ": no such mount point (the caster answered with its sourcetable; `aerie rtk " +
         "sourcetable ntrip://HOST:PORT` lists its mount points)");
  } else if (h.status == 401) {
    fail(name_ + ": 401 Unauthorized: the caster refused " +
         (source_.user.empty() ? std::string("a request without user:password")
                               : "user '" + source_.user + "' (wrong user or password)"));
  } else if (h.status == 404) {
    fail(name_ + ": 404 Not Found: no such mount point");
  } else {
    fail(name_ + ": the caster answered " + std::to_string(h.status) + " " + h.reason);
  }
  return false;
}

void RtcmNtripTransport::on_body(std::span<const std::uint8_t> bytes) {
  if (!accept_head() || !streaming_) return;
  framer_.feed(bytes, [this](std::span<const std::uint8_t> frame) {
    if (auto p = ntrip::station_position(frame)) base_ = p;
  });
  handlers_.bytes(bytes);
}

void RtcmNtripTransport::send_gga() {
  const std::optional<Geodetic>& at = base_ ? base_ : source_.gga_position;
  if (!open_ || !at) return;
  auto line =
      std::make_shared<std::string>(ntrip::gga_sentence(*at, std::chrono::system_clock::now()));
  asio::async_write(socket_, asio::buffer(*line),
                    guard_.wrap([this, line](const error_code& ec, std::size_t) {
                      if (ec) fail("GGA to " + name_ + ": " + ec.message());
                    }));
}

void RtcmNtripTransport::fail(const std::string& reason) {
  if (!open_) return;
  const auto failed = handlers_.failed;
  close();
  failed(reason);
}

void RtcmNtripTransport::close() {
  guard_.next();
  open_ = false;
  streaming_ = false;
  gga_timer_.reset();
  error_code ignored;
  resolver_.cancel();
  if (socket_.is_open()) socket_.close(ignored);
}

}  // namespace aerie
