#include "groundstation/rtcm_source.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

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
    if (std::find(kRtcmSerialBauds.begin(), kRtcmSerialBauds.end(), s.baud) ==
        kRtcmSerialBauds.end()) {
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

asio::ip::address RtcmSource::ip() const { return parse_ip(url(), address); }

}  // namespace aerie
