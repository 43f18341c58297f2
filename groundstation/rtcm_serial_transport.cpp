#include "groundstation/rtcm_serial_transport.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

namespace {

std::string errno_text() { return std::strerror(errno); }

// The termios constant of a baud rate of kRtcmSerialBauds; B0 for any other.
speed_t baud_constant(int baud) {
  switch (baud) {
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

}  // namespace

RtcmSerialTransport::RtcmSerialTransport(RealtimeExecutor& executor, const RtcmSource& source)
    : path_(source.path), baud_(source.baud), device_(executor.io_context()) {
  if (::access(path_.c_str(), R_OK) != 0) {
    throw std::runtime_error("rtcm source " + source.url() + ": cannot open " + path_ + ": " +
                             errno_text());
  }
}

void RtcmSerialTransport::fail(const std::string& reason) {
  const auto failed = handlers_.failed;
  close();
  failed(reason);
}

void RtcmSerialTransport::open(RtcmTransportHandlers handlers) {
  handlers_ = std::move(handlers);
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    fail("cannot open " + path_ + ": " + errno_text());
    return;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    fail(path_ + " is not a serial device (tcgetattr: " + why + ")");
    return;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  const speed_t speed = baud_constant(baud_);
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    fail("cannot set raw mode on " + path_ + ": " + why);
    return;
  }
  error_code ec;
  device_.assign(fd, ec);
  if (ec) {
    ::close(fd);
    fail("cannot watch " + path_ + ": " + ec.message());
    return;
  }
  handlers_.connected();
  read();
}

void RtcmSerialTransport::read() {
  device_.async_read_some(
      asio::buffer(buffer_), guard_.wrap([this](const error_code& ec, std::size_t n) {
        if (ec) {
          fail(ec == asio::error::eof ? std::string("closed by the other end") : ec.message());
          return;
        }
        auto again = guard_.wrap([this] { read(); });
        handlers_.bytes(std::span(buffer_.data(), n));
        again();  // only when bytes() did not close the transport
      }));
}

void RtcmSerialTransport::close() {
  guard_.next();
  error_code ignored;
  if (device_.is_open()) device_.close(ignored);
}

}  // namespace aerie
