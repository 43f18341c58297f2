#include "agent/fleet/rtcm_udp_link.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/ip/address_v4.hpp>
#include <stdexcept>

#include "protocol/codec.hpp"
#include "protocol/message_checks.hpp"

namespace aerie::fleet {

namespace asio = boost::asio;

RtcmUdpLink::RtcmUdpLink(asio::io_context& io, const std::string& address, std::uint16_t port,
                         Handler handler)
    : socket_(io), handler_(std::move(handler)) {
  boost::system::error_code ec;
  const asio::ip::address_v4 ip = asio::ip::make_address_v4(address, ec);
  if (ec) throw std::invalid_argument("RTCM UDP link: '" + address + "' is not an IPv4 address");
  const asio::ip::udp::endpoint at(ip, port);
  socket_.open(asio::ip::udp::v4(), ec);
  if (!ec) socket_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) socket_.bind(at, ec);
  if (ec)
    throw std::runtime_error("RTCM UDP link: cannot bind " + address + ":" + std::to_string(port) +
                             ": " + ec.message());
  port_ = socket_.local_endpoint().port();
  receive();
}

RtcmUdpLink::~RtcmUdpLink() {
  boost::system::error_code ignored;
  socket_.close(ignored);
}

void RtcmUdpLink::receive() {
  socket_.async_receive_from(
      asio::buffer(buffer_), from_, [this](const boost::system::error_code& ec, std::size_t n) {
        if (ec == asio::error::operation_aborted) return;  // closed
        if (!ec) {
          ++stats_.datagrams;
          auto msg = decode<aerie_msgs::rtcm_t>(std::span<const std::uint8_t>(buffer_.data(), n));
          if (!msg) {
            if (stats_.undecodable++ % 1000 == 0)
              spdlog::warn("RTCM UDP link: dropped a datagram from {} ({} so far): {}",
                           from_.address().to_string(), stats_.undecodable, msg.error().message);
          } else if (std::string problem = check_message(*msg); !problem.empty()) {
            if (stats_.invalid++ % 1000 == 0)
              spdlog::warn("RTCM UDP link: dropped an invalid rtcm_t from {} ({} so far): {}",
                           from_.address().to_string(), stats_.invalid, problem);
          } else {
            ++stats_.passed;
            if (handler_) handler_(*msg);
          }
        }
        receive();
      });
}

}  // namespace aerie::fleet
