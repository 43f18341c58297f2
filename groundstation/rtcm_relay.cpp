#include "groundstation/rtcm_relay.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/read.hpp>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>

#include "protocol/channels.hpp"
#include "protocol/codec.hpp"

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

namespace {

[[noreturn]] void bad_url(std::string_view url, const std::string& why) {
  throw std::invalid_argument("rtcm source '" + std::string(url) + "': " + why);
}

// "HOST:PORT" or "[V6]:PORT"; host may be empty.
std::pair<std::string, std::uint16_t> host_port(std::string_view url, std::string_view s) {
  std::string_view host;
  std::string_view port;
  if (!s.empty() && s.front() == '[') {
    const auto close = s.find(']');
    if (close == std::string_view::npos || close + 1 >= s.size() || s[close + 1] != ':') {
      bad_url(url, "expected [IPv6]:PORT");
    }
    host = s.substr(1, close - 1);
    port = s.substr(close + 2);
  } else {
    const auto colon = s.rfind(':');
    if (colon == std::string_view::npos) bad_url(url, "missing ':PORT'");
    host = s.substr(0, colon);
    port = s.substr(colon + 1);
  }
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || end != port.data() + port.size() || value > 65535) {
    bad_url(url, "'" + std::string(port) + "' is not a port number (0..65535)");
  }
  return {std::string(host), static_cast<std::uint16_t>(value)};
}

std::map<std::string, std::string> query(std::string_view url, std::string_view q) {
  std::map<std::string, std::string> out;
  while (!q.empty()) {
    const auto amp = q.find('&');
    const std::string_view item = q.substr(0, amp);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos)
      bad_url(url, "query item '" + std::string(item) + "' has no '='");
    out[std::string(item.substr(0, eq))] = std::string(item.substr(eq + 1));
    q = amp == std::string_view::npos ? std::string_view{} : q.substr(amp + 1);
  }
  return out;
}

template <class T>
T number(std::string_view url, const std::string& key, const std::string& text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    bad_url(url, key + "='" + text + "' is not a number");
  }
  return value;
}

asio::ip::address parse_ip(std::string_view url, const std::string& host) {
  error_code ec;
  const auto ip = asio::ip::make_address(host, ec);
  if (ec) {
    bad_url(url, "'" + host + "' is not a numeric IP address (names are not resolved)");
  }
  return ip;
}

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

std::string errno_text() { return std::strerror(errno); }

}  // namespace

RtcmSource RtcmSource::parse(std::string_view url) {
  const auto sep = url.find("://");
  if (sep == std::string_view::npos) {
    bad_url(url, "expected tcp://IP:PORT, udp://[IP]:PORT, serial://DEVICE or file://PATH");
  }
  const std::string_view scheme = url.substr(0, sep);
  std::string_view rest = url.substr(sep + 3);
  std::map<std::string, std::string> q;
  if (const auto qm = rest.find('?'); qm != std::string_view::npos) {
    q = query(url, rest.substr(qm + 1));
    rest = rest.substr(0, qm);
  }
  const auto take = [&](const std::string& key) -> std::optional<std::string> {
    auto it = q.find(key);
    if (it == q.end()) return std::nullopt;
    std::string v = it->second;
    q.erase(it);
    return v;
  };

  RtcmSource s;
  if (scheme == "tcp") {
    s.kind = Kind::kTcpClient;
    auto [host, port] = host_port(url, rest);
    if (host.empty()) bad_url(url, "a TCP source needs the server's address");
    if (port == 0) bad_url(url, "a TCP source needs a port other than 0");
    parse_ip(url, host);
    s.address = host;
    s.port = port;
  } else if (scheme == "udp") {
    s.kind = Kind::kUdpListen;
    auto [host, port] = host_port(url, rest);
    s.address = host.empty() ? "0.0.0.0" : host;
    parse_ip(url, s.address);
    s.port = port;
  } else if (scheme == "serial") {
    s.kind = Kind::kSerial;
    if (rest.empty()) bad_url(url, "no device path");
    s.path = std::string(rest);
    if (auto b = take("baud")) s.baud = number<int>(url, "baud", *b);
    if (baud_constant(s.baud) == B0) {
      bad_url(url, "baud rate " + std::to_string(s.baud) +
                       " is not one of 4800 9600 19200 38400 57600 115200 230400 460800 921600");
    }
  } else if (scheme == "file") {
    s.kind = Kind::kFile;
    if (rest.empty()) bad_url(url, "no file path");
    s.path = std::string(rest);
    if (auto r = take("rate")) s.rate_bytes_per_s = number<double>(url, "rate", *r);
    if (s.rate_bytes_per_s < 0) bad_url(url, "rate must be >= 0 [bytes/s]");
    if (auto l = take("loop")) s.loop = *l == "1" || *l == "true";
  } else {
    bad_url(url, "unknown scheme '" + std::string(scheme) + "' (tcp, udp, serial, file)");
  }
  if (!q.empty()) bad_url(url, "unknown option '" + q.begin()->first + "'");
  return s;
}

std::string RtcmSource::url() const {
  const auto hp = [&] {
    const bool v6 = address.find(':') != std::string::npos;
    return (v6 ? "[" + address + "]" : address) + ":" + std::to_string(port);
  };
  switch (kind) {
    case Kind::kTcpClient:
      return "tcp://" + hp();
    case Kind::kUdpListen:
      return "udp://" + hp();
    case Kind::kSerial:
      return "serial://" + path + "?baud=" + std::to_string(baud);
    case Kind::kFile: {
      std::string u = "file://" + path;
      if (rate_bytes_per_s > 0) u += "?rate=" + std::to_string(rate_bytes_per_s);
      if (loop) u += std::string(rate_bytes_per_s > 0 ? "&" : "?") + "loop=1";
      return u;
    }
  }
  return "?";
}

// Wraps an asynchronous completion handler so that it does nothing once the relay is gone or
// the source it was started on has been closed since.
template <class Handler>
auto RtcmRelay::guard(Handler h) {
  return [this, alive = std::weak_ptr<bool>(alive_), gen = generation_,
          h = std::move(h)](auto&&... args) mutable {
    if (alive.expired() || gen != generation_) return;
    h(std::forward<decltype(args)>(args)...);
  };
}

namespace {
RtcmRelayCoreOptions core_options(const RtcmRelayOptions& o) {
  RtcmRelayCoreOptions c;
  c.source_name = o.source.url();
  c.rate_window = o.rate_window;
  c.sender = o.sender;
  return c;
}
}  // namespace

RtcmRelay::RtcmRelay(Bus& bus, RealtimeExecutor& executor, RtcmRelayOptions options)
    : executor_(executor),
      options_(std::move(options)),
      tcp_(executor.io_context()),
      udp_in_(executor.io_context()),
      udp_out_(executor.io_context()),
      serial_(executor.io_context()),
      core_(bus, executor, core_options(options_),
            options_.udp_enabled
                ? RtcmDatagramSink([this](std::span<const std::uint8_t> d) { return send_udp(d); })
                : RtcmDatagramSink{}),
      backoff_(options_.backoff_initial) {
  if (options_.stall_timeout <= Duration::zero() || options_.backoff_initial <= Duration::zero() ||
      options_.backoff_max <= Duration::zero() || options_.file_tick <= Duration::zero() ||
      options_.rate_window <= Duration::zero()) {
    throw std::invalid_argument(
        "rtcm relay: stall_timeout, backoff_initial, backoff_max, file_tick and rate_window must "
        "be positive");
  }
  const RtcmSource& src = options_.source;

  if (options_.udp_enabled) {
    error_code ec;
    const auto ip = asio::ip::make_address_v4(options_.udp_address, ec);
    if (ec) {
      throw std::invalid_argument("rtcm relay: UDP link address '" + options_.udp_address +
                                  "' is not an IPv4 address");
    }
    udp_out_endpoint_ = asio::ip::udp::endpoint(ip, options_.udp_port);
    udp_out_.open(asio::ip::udp::v4(), ec);
    if (!ec) udp_out_.set_option(asio::socket_base::broadcast(true), ec);
    if (!ec) udp_out_.non_blocking(true, ec);
    if (ec) {
      throw std::runtime_error("rtcm relay: cannot open the UDP link socket for " +
                               options_.udp_address + ": " + ec.message());
    }
  }

  switch (src.kind) {
    case RtcmSource::Kind::kTcpClient:
      tcp_endpoint_ = asio::ip::tcp::endpoint(parse_ip(src.url(), src.address), src.port);
      break;
    case RtcmSource::Kind::kUdpListen:
      udp_in_endpoint_ = asio::ip::udp::endpoint(parse_ip(src.url(), src.address), src.port);
      break;
    case RtcmSource::Kind::kSerial:
    case RtcmSource::Kind::kFile:
      if (::access(src.path.c_str(), R_OK) != 0) {
        throw std::runtime_error("rtcm source " + src.url() + ": cannot open " + src.path + ": " +
                                 errno_text());
      }
      break;
  }

  open();
  // A udp://, serial:// or file:// source that cannot be set up on the first try is a
  // configuration error (a TCP server that is not up yet is not: it is retried).
  if (state_ == RtcmSourceState::kWaitingToReconnect && src.kind != RtcmSource::Kind::kTcpClient) {
    const std::string why = last_error_;
    close();
    throw std::runtime_error("rtcm source " + src.url() + ": " + why);
  }

  const Duration check = std::clamp<Duration>(
      options_.stall_timeout / 10, std::chrono::milliseconds(10), std::chrono::seconds(1));
  watchdog_timer_ = executor_.every(check, [this] { watchdog(); });
}

RtcmRelay::~RtcmRelay() {
  *alive_ = false;
  alive_.reset();
  close();
}

void RtcmRelay::open() {
  ++generation_;
  if (opens_++ > 0) spdlog::info("rtcm relay: reopening {}", options_.source.url());
  state_ = RtcmSourceState::kConnecting;
  last_rx_ = executor_.now();
  switch (options_.source.kind) {
    case RtcmSource::Kind::kTcpClient:
      open_tcp();
      break;
    case RtcmSource::Kind::kUdpListen:
      open_udp();
      break;
    case RtcmSource::Kind::kSerial:
      open_serial();
      break;
    case RtcmSource::Kind::kFile:
      open_file();
      break;
  }
}

void RtcmRelay::open_tcp() {
  tcp_ = asio::ip::tcp::socket(executor_.io_context());
  tcp_.async_connect(tcp_endpoint_, guard([this](const error_code& ec) {
                       if (ec) {
                         fail("connect to " + options_.source.url() + ": " + ec.message());
                         return;
                       }
                       error_code ignored;
                       tcp_.set_option(asio::ip::tcp::no_delay(true), ignored);
                       state_ = RtcmSourceState::kConnected;
                       last_rx_ = executor_.now();
                       spdlog::info("rtcm relay: connected to {}", options_.source.url());
                       read_stream();
                     }));
}

void RtcmRelay::open_udp() {
  error_code ec;
  udp_in_.open(udp_in_endpoint_.protocol(), ec);
  if (!ec) udp_in_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) udp_in_.bind(udp_in_endpoint_, ec);
  if (ec) {
    fail("cannot listen on " + options_.source.url() + ": " + ec.message());
    return;
  }
  udp_in_port_ = udp_in_.local_endpoint(ec).port();
  state_ = RtcmSourceState::kConnected;
  read_datagram();
}

void RtcmRelay::open_serial() {
  const std::string& path = options_.source.path;
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    fail("cannot open " + path + ": " + errno_text());
    return;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    fail(path + " is not a serial device (tcgetattr: " + why + ")");
    return;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  const speed_t speed = baud_constant(options_.source.baud);
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    fail("cannot set raw mode on " + path + ": " + why);
    return;
  }
  error_code ec;
  serial_.assign(fd, ec);
  if (ec) {
    ::close(fd);
    fail("cannot watch " + path + ": " + ec.message());
    return;
  }
  state_ = RtcmSourceState::kConnected;
  read_stream();
}

void RtcmRelay::open_file() {
  const std::string& path = options_.source.path;
  file_fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (file_fd_ < 0) {
    fail("cannot open " + path + ": " + errno_text());
    return;
  }
  state_ = RtcmSourceState::kConnected;
  if (options_.source.rate_bytes_per_s > 0) {
    file_timer_ = executor_.every(
        options_.file_tick, [this] { file_tick(); }, Duration::zero());
  } else {
    executor_.post(guard([this] { file_tick(); }));
  }
}

void RtcmRelay::file_tick() {
  if (file_fd_ < 0) return;
  std::size_t want = buffer_.size();
  if (options_.source.rate_bytes_per_s > 0) {
    // Carry the fractional part so the long-run rate is exact.
    const double exact =
        options_.source.rate_bytes_per_s * to_seconds(options_.file_tick) + file_carry_;
    want = std::min<std::size_t>(static_cast<std::size_t>(exact), buffer_.size());
    file_carry_ = exact - static_cast<double>(want);
    if (want == 0) return;
  }
  const ssize_t n = ::read(file_fd_, buffer_.data(), want);
  if (n < 0) {
    fail("read " + options_.source.path + ": " + errno_text());
    return;
  }
  if (n == 0) {
    if (options_.source.loop) {
      ::lseek(file_fd_, 0, SEEK_SET);
      if (options_.source.rate_bytes_per_s <= 0) executor_.post(guard([this] { file_tick(); }));
      return;
    }
    core_.finish();
    close();
    state_ = RtcmSourceState::kFinished;
    spdlog::info("rtcm relay: end of {}", options_.source.path);
    return;
  }
  on_bytes(std::span(buffer_.data(), static_cast<std::size_t>(n)));
  if (options_.source.rate_bytes_per_s <= 0 && file_fd_ >= 0) {
    executor_.post(guard([this] { file_tick(); }));
  }
}

void RtcmRelay::read_stream() {
  auto handler = guard([this](const error_code& ec, std::size_t n) {
    if (ec) {
      fail(ec == asio::error::eof ? std::string("closed by the other end") : ec.message());
      return;
    }
    on_bytes(std::span(buffer_.data(), n));
    // on_bytes never closes the source, so it is still ours.
    read_stream();
  });
  if (options_.source.kind == RtcmSource::Kind::kTcpClient) {
    tcp_.async_read_some(asio::buffer(buffer_), std::move(handler));
  } else {
    serial_.async_read_some(asio::buffer(buffer_), std::move(handler));
  }
}

void RtcmRelay::read_datagram() {
  udp_in_.async_receive(asio::buffer(buffer_), guard([this](const error_code& ec, std::size_t n) {
                          if (ec) {
                            fail("receive on " + options_.source.url() + ": " + ec.message());
                            return;
                          }
                          on_bytes(std::span(buffer_.data(), n));
                          read_datagram();
                        }));
}

void RtcmRelay::on_bytes(std::span<const std::uint8_t> bytes) {
  last_rx_ = executor_.now();
  if (core_.feed(bytes) > 0) backoff_ = options_.backoff_initial;
}

bool RtcmRelay::send_udp(std::span<const std::uint8_t> datagram) {
  error_code ec;
  udp_out_.send_to(asio::buffer(datagram.data(), datagram.size()), udp_out_endpoint_, 0, ec);
  if (ec) {
    if (udp_failures_++ == 0 || udp_failures_ % 1000 == 0) {
      spdlog::warn("rtcm relay: UDP send to {}:{} failed ({} so far): {}", options_.udp_address,
                   options_.udp_port, udp_failures_, ec.message());
    }
    return false;
  }
  return true;
}

void RtcmRelay::close() {
  ++generation_;
  error_code ignored;
  if (tcp_.is_open()) tcp_.close(ignored);
  if (udp_in_.is_open()) udp_in_.close(ignored);
  if (serial_.is_open()) serial_.close(ignored);
  if (file_fd_ >= 0) {
    ::close(file_fd_);
    file_fd_ = -1;
  }
  file_timer_.reset();
  core_.discard_pending();  // the rest of a cut frame will not come
}

void RtcmRelay::fail(const std::string& reason) {
  close();
  last_error_ = reason;
  state_ = RtcmSourceState::kWaitingToReconnect;
  spdlog::warn("rtcm relay: {}; reopening in {:.1f} s", reason, to_seconds(backoff_));
  const Duration wait = backoff_;
  backoff_ = std::min(backoff_ * 2, options_.backoff_max);
  reopen_timer_ = executor_.after(wait, [this] { open(); });
}

void RtcmRelay::watchdog() {
  if (state_ != RtcmSourceState::kConnecting && state_ != RtcmSourceState::kConnected) return;
  if (options_.source.kind == RtcmSource::Kind::kFile) return;  // a file cannot stall
  const Duration silent = executor_.now() - last_rx_;
  if (silent >= options_.stall_timeout) {
    fail(std::string(state_ == RtcmSourceState::kConnecting ? "connecting" : "no data") + " for " +
         std::to_string(to_seconds(silent)).substr(0, 4) + " s");
  }
}

RtcmRelayHealth RtcmRelay::health() const {
  RtcmRelayHealth h = core_.health();
  h.source.url = options_.source.url();
  h.source.state = state_;
  h.source.last_error = last_error_;
  h.source.reconnects = opens_ > 0 ? opens_ - 1 : 0;
  return h;
}

}  // namespace aerie
