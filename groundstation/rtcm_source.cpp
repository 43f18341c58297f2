#include "groundstation/rtcm_source.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

namespace {

// `url` with the password of "SCHEME://USER:PASSWORD@..." as "***": errors never show it.
std::string redacted(std::string_view url) {
  std::string u(url);
  const auto sep = u.find("://");
  if (sep == std::string::npos) return u;
  const auto at = u.find('@', sep + 3);
  if (at == std::string::npos) return u;
  const auto colon = u.find(':', sep + 3);
  if (colon == std::string::npos || colon > at) return u;
  return u.replace(colon + 1, at - colon - 1, "***");
}

[[noreturn]] void bad_url(std::string_view url, const std::string& why) {
  throw std::invalid_argument("rtcm source '" + redacted(url) + "': " + why);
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

std::string percent_decode(std::string_view url, std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    unsigned v = 0;
    if (i + 2 >= s.size() ||
        std::from_chars(s.data() + i + 1, s.data() + i + 3, v, 16).ptr != s.data() + i + 3) {
      bad_url(url, "a '%' in the user or password is not followed by two hex digits");
    }
    out += static_cast<char>(v);
    i += 2;
  }
  return out;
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

// "LAT,LON,HEIGHT" [deg, deg, m].
Geodetic parse_position(std::string_view url, const std::string& text) {
  std::vector<double> v;
  std::string_view rest = text;
  while (true) {
    const auto comma = rest.find(',');
    v.push_back(number<double>(url, "gga", std::string(rest.substr(0, comma))));
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  if (v.size() != 3) bad_url(url, "gga='" + text + "' is not LAT,LON,HEIGHT");
  if (!std::isfinite(v[0]) || std::abs(v[0]) > 90 || !std::isfinite(v[1]) || std::abs(v[1]) > 180 ||
      !std::isfinite(v[2]) || std::abs(v[2]) > 1e5) {
    bad_url(url, "gga='" + text +
                     "' is out of range (latitude -90..90, longitude -180..180 [deg], height "
                     "within 100 km [m])");
  }
  return Geodetic{v[0], v[1], v[2]};
}

}  // namespace

NtripUrl parse_ntrip_url(std::string_view url, std::string_view rest) {
  NtripUrl n;
  const auto slash = rest.find('/');
  std::string_view authority = rest.substr(0, slash);
  if (slash != std::string_view::npos) n.mount = std::string(rest.substr(slash + 1));
  if (n.mount.find('/') != std::string::npos) bad_url(url, "a mount point has no '/'");
  if (const auto at = authority.rfind('@'); at != std::string_view::npos) {
    const std::string_view cred = authority.substr(0, at);
    const auto colon = cred.find(':');
    n.user = percent_decode(url, cred.substr(0, colon));
    if (colon != std::string_view::npos) n.password = percent_decode(url, cred.substr(colon + 1));
    authority = authority.substr(at + 1);
  }
  auto [host, port] = host_port(url, authority);
  n.host = host;
  n.port = port;
  return n;
}

RtcmSource RtcmSource::parse(std::string_view url) {
  const auto sep = url.find("://");
  if (sep == std::string_view::npos) {
    bad_url(url,
            "expected tcp://IP:PORT, udp://[IP]:PORT, serial://DEVICE, file://PATH or "
            "ntrip://[USER[:PASSWORD]@]HOST:PORT/MOUNT");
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
  } else if (scheme == "ntrip") {
    s.kind = Kind::kNtrip;
    const NtripUrl n = parse_ntrip_url(url, rest);
    if (n.host.empty()) bad_url(url, "an NTRIP source needs the caster's host");
    if (n.port == 0) bad_url(url, "an NTRIP caster needs a port other than 0 (2101 is usual)");
    if (n.mount.empty()) {
      bad_url(url,
              "no mount point (ntrip://HOST:PORT/MOUNT; aerie rtk sourcetable ntrip://HOST:PORT "
              "lists them)");
    }
    s.address = n.host;
    s.port = n.port;
    s.user = n.user;
    s.password = n.password;
    s.mount = n.mount;
    if (auto v = take("version")) {
      if (*v != "1" && *v != "2") bad_url(url, "version='" + *v + "' is not 1 or 2");
      s.ntrip_version = *v == "1" ? 1 : 2;
    }
    if (auto g = take("gga")) s.gga_position = parse_position(url, *g);
  } else {
    bad_url(url, "unknown scheme '" + std::string(scheme) + "' (tcp, udp, serial, file, ntrip)");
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
    case Kind::kNtrip: {
      std::string u = "ntrip://";
      if (!user.empty()) u += user + (password.empty() ? "" : ":***") + "@";
      u += hp() + "/" + mount;
      if (ntrip_version != 2) u += "?version=1";
      return u;
    }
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
