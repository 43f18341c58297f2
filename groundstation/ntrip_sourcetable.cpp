#include "groundstation/ntrip_sourcetable.hpp"

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <charconv>
#include <functional>
#include <optional>
#include <stdexcept>

#include "groundstation/ntrip_protocol.hpp"
#include "groundstation/rtcm_source.hpp"

namespace aerie::ntrip {
namespace asio = boost::asio;
using boost::system::error_code;

namespace {

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  while (true) {
    const auto at = line.find(sep);
    out.push_back(line.substr(0, at));
    if (at == std::string_view::npos) return out;
    line = line.substr(at + 1);
  }
}

double coordinate(std::string_view text, std::size_t line, const char* what) {
  if (text.empty()) return 0;
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw std::invalid_argument("sourcetable line " + std::to_string(line) + ": " + what + " '" +
                                std::string(text) + "' is not a number");
  }
  return v;
}

}  // namespace

Sourcetable parse_sourcetable(std::string_view text) {
  Sourcetable t;
  std::size_t number = 0;
  for (std::string_view line : split(text, '\n')) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line == "ENDSOURCETABLE") break;
    if (line.rfind("STR;", 0) != 0) {
      t.other.emplace_back(line);
      continue;
    }
    const auto f = split(line, ';');
    const auto field = [&](std::size_t i) {
      return i < f.size() ? std::string(f[i]) : std::string();
    };
    SourcetableStream s;
    s.mount = field(1);
    if (s.mount.empty()) {
      throw std::invalid_argument("sourcetable line " + std::to_string(number) +
                                  ": STR line without a mount point");
    }
    s.identifier = field(2);
    s.format = field(3);
    s.format_details = field(4);
    s.carrier = field(5);
    s.nav_system = field(6);
    s.network = field(7);
    s.country = field(8);
    s.latitude_deg = f.size() > 9 ? coordinate(f[9], number, "latitude") : 0;
    s.longitude_deg = f.size() > 10 ? coordinate(f[10], number, "longitude") : 0;
    s.nmea = field(11) == "1";
    s.authentication = field(15);
    t.streams.push_back(std::move(s));
  }
  return t;
}

Sourcetable fetch_sourcetable(std::string_view url, std::chrono::milliseconds timeout) {
  constexpr std::string_view kScheme = "ntrip://";
  if (url.substr(0, kScheme.size()) != kScheme) {
    throw std::invalid_argument("'" + std::string(url) + "': expected ntrip://HOST:PORT");
  }
  const NtripUrl n = parse_ntrip_url(url, url.substr(kScheme.size()));
  if (!n.mount.empty()) {
    throw std::invalid_argument("'" + std::string(url) +
                                "': a sourcetable is asked of the caster, not of a mount point "
                                "(ntrip://HOST:PORT)");
  }
  if (n.host.empty() || n.port == 0) {
    throw std::invalid_argument("'" + std::string(url) + "': no caster host or port");
  }
  const std::string caster = "caster " + n.host + ":" + std::to_string(n.port);

  asio::io_context io;
  asio::ip::tcp::resolver resolver(io);
  asio::ip::tcp::socket socket(io);
  const std::string req = request(n.host, n.port, "", n.user, n.password, 2);
  std::string body;
  AnswerReader reader([&](std::span<const std::uint8_t> b) {
    body.append(reinterpret_cast<const char*>(b.data()), b.size());
  });
  std::array<std::uint8_t, 8192> buf{};
  std::optional<std::string> error;
  bool finished = false;
  std::function<void()> read = [&] {
    socket.async_read_some(asio::buffer(buf), [&](const error_code& ec, std::size_t got) {
      try {
        if (ec == asio::error::eof) {
          reader.finish();
        } else if (ec) {
          error = ec.message();
          return;
        } else {
          reader.feed(std::span(buf.data(), got));
        }
      } catch (const std::runtime_error& e) {
        error = e.what();
        return;
      }
      if (reader.head() && !reader.head()->is_sourcetable()) {
        const auto& h = *reader.head();
        error = h.form == AnswerHead::Form::kIcy
                    ? std::string("answered with a stream, not a sourcetable")
                    : std::to_string(h.status) + " " + h.reason +
                          (h.status == 401 ? " (wrong or missing user:password)" : "");
        return;
      }
      if (reader.done()) {
        finished = true;
        return;
      }
      read();
    });
  };
  resolver.async_resolve(
      n.host, std::to_string(n.port), asio::ip::tcp::resolver::numeric_service,
      [&](const error_code& ec, const asio::ip::tcp::resolver::results_type& r) {
        if (ec) {
          error = "cannot resolve " + n.host + ": " + ec.message();
          return;
        }
        asio::async_connect(socket, r, [&](const error_code& cec, const auto&) {
          if (cec) {
            error = "cannot connect: " + cec.message();
            return;
          }
          asio::async_write(socket, asio::buffer(req), [&](const error_code& wec, std::size_t) {
            if (wec) error = "cannot send the request: " + wec.message();
          });
          read();
        });
      });
  io.run_for(timeout);
  if (error) throw std::runtime_error(caster + ": " + *error);
  if (!finished) {
    throw std::runtime_error(caster + ": no whole sourcetable within " +
                             std::to_string(timeout.count()) + " ms");
  }
  try {
    return parse_sourcetable(body);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(caster + ": " + e.what());
  }
}

}  // namespace aerie::ntrip
