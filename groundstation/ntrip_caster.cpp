#include "groundstation/ntrip_caster.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <boost/asio/write.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <cstdio>
#include <stdexcept>

#include "groundstation/ntrip_gga.hpp"
#include "groundstation/ntrip_protocol.hpp"
#include "groundstation/rtcm_source.hpp"

namespace aerie {
namespace asio = boost::asio;
namespace http = boost::beast::http;
using boost::system::error_code;

NtripCasterOptions NtripCasterOptions::parse(std::string_view url) {
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("rtcm serve '" + std::string(url) + "': " + why);
  };
  constexpr std::string_view kScheme = "ntrip://";
  if (url.substr(0, kScheme.size()) != kScheme)
    bad("expected ntrip://[USER:PASSWORD@][IP]:PORT/MOUNT");
  NtripUrl n;
  try {
    n = parse_ntrip_url(url, url.substr(kScheme.size()));
  } catch (const std::invalid_argument& e) {
    // The message of the URL parser names the URL as a source; say what it is here.
    std::string m = e.what();
    const auto colon = m.find("': ");
    bad(colon == std::string::npos ? m : m.substr(colon + 3));
  }
  if (n.mount.empty()) bad("no mount point (ntrip://:2101/AERIE)");
  NtripCasterOptions o;
  o.address = n.host.empty() ? "0.0.0.0" : n.host;
  error_code ec;
  asio::ip::make_address(o.address, ec);
  if (ec) bad("'" + o.address + "' is not a numeric IP address to listen on");
  o.port = n.port;
  o.mount = n.mount;
  o.user = n.user;
  o.password = n.password;
  return o;
}

std::string NtripCasterOptions::url() const {
  std::string u = "ntrip://";
  if (!user.empty()) u += user + (password.empty() ? "" : ":***") + "@";
  const bool v6 = address.find(':') != std::string::npos;
  return u + (v6 ? "[" + address + "]" : address) + ":" + std::to_string(port) + "/" + mount;
}

struct NtripCaster::Session {
  explicit Session(asio::io_context& io) : socket(io) {}
  asio::ip::tcp::socket socket;
  http::request_parser<http::empty_body> parser;
  std::string in;  // request bytes not yet taken by the parser
  std::array<char, 4096> buf{};
  bool asked = false;      // the request was answered
  bool streaming = false;  // gets the frames
  bool v2 = false;         // NTRIP 2: chunked
  bool closing = false;    // closes once `out` is written
  bool writing = false;
  std::string out, sending;
};

NtripCaster::NtripCaster(RealtimeExecutor& executor, NtripCasterOptions options)
    : executor_(executor), options_(std::move(options)), acceptor_(executor.io_context()) {
  if (options_.mount.empty()) throw std::invalid_argument("ntrip caster: empty mount point");
  error_code ec;
  const auto ip = asio::ip::make_address(options_.address, ec);
  if (ec) {
    throw std::invalid_argument("ntrip caster: '" + options_.address +
                                "' is not a numeric IP address");
  }
  const asio::ip::tcp::endpoint at(ip, options_.port);
  acceptor_.open(at.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(at, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("ntrip caster: cannot listen on " + options_.url() + ": " +
                             ec.message());
  }
  port_ = acceptor_.local_endpoint().port();
  accept();
}

NtripCaster::~NtripCaster() {
  guard_.next();
  error_code ignored;
  acceptor_.close(ignored);
  for (auto& s : sessions_) s->socket.close(ignored);
}

void NtripCaster::accept() {
  acceptor_.async_accept(guard_.wrap([this](const error_code& ec, asio::ip::tcp::socket sock) {
    if (ec) {
      if (ec != asio::error::operation_aborted)
        spdlog::warn("ntrip caster: accept: {}", ec.message());
      if (ec == asio::error::operation_aborted) return;
    } else {
      ++stats_.connections;
      auto s = std::make_shared<Session>(executor_.io_context());
      s->socket = std::move(sock);
      error_code ignored;
      s->socket.set_option(asio::ip::tcp::no_delay(true), ignored);
      s->socket.non_blocking(true, ignored);
      sessions_.push_back(s);
      read(s);
    }
    accept();
  }));
}

void NtripCaster::read(const std::shared_ptr<Session>& s) {
  s->socket.async_read_some(
      asio::buffer(s->buf), guard_.wrap([this, s](const error_code& ec, std::size_t n) {
        if (ec) {
          drop(s);
          return;
        }
        if (!s->asked) {
          s->in.append(s->buf.data(), n);
          error_code pec;
          const std::size_t used = s->parser.put(asio::buffer(s->in), pec);
          s->in.erase(0, used);
          if (pec && pec != http::error::need_more) {
            ++stats_.refused;
            answer_and_close(s, "HTTP/1.0 400 Bad Request\r\nContent-Length: 0\r\n\r\n");
            return;
          }
          if (s->parser.is_header_done()) on_request(s);
          if (!s->asked && s->in.size() > 8192) {
            ++stats_.refused;
            answer_and_close(s, "HTTP/1.0 400 Bad Request\r\nContent-Length: 0\r\n\r\n");
            return;
          }
        }
        read(s);  // later bytes (GGA) are read and ignored; a close is noticed
      }));
}

void NtripCaster::on_request(const std::shared_ptr<Session>& s) {
  s->asked = true;
  s->in.clear();
  const auto& req = s->parser.get();
  s->v2 = req.find("Ntrip-Version") != req.end() &&
          std::string(req["Ntrip-Version"]).find("Ntrip/2") != std::string::npos;
  const std::string proto = s->v2 ? "HTTP/1.1 " : "HTTP/1.0 ";
  const std::string v2_head = s->v2 ? "Ntrip-Version: Ntrip/2.0\r\n" : "";
  std::string target(req.target());
  if (req.method() != http::verb::get) {
    ++stats_.refused;
    answer_and_close(s, proto + "405 Method Not Allowed\r\n" + v2_head +
                            "Content-Length: 0\r\nConnection: close\r\n\r\n");
    return;
  }
  const bool ours = target == "/" + options_.mount;
  if (!ours && (target == "/" || !s->v2)) {
    ++stats_.sourcetables;
    const std::string table = sourcetable();
    const std::string head =
        s->v2 ? "HTTP/1.1 200 OK\r\n" + v2_head + "Content-Type: gnss/sourcetable\r\n"
              : std::string("SOURCETABLE 200 OK\r\nContent-Type: text/plain\r\n");
    answer_and_close(s, head + "Server: " + std::string(ntrip::kUserAgent) +
                            "\r\nContent-Length: " + std::to_string(table.size()) +
                            "\r\nConnection: close\r\n\r\n" + table);
    return;
  }
  if (!ours) {
    ++stats_.refused;
    answer_and_close(s, proto + "404 Not Found\r\n" + v2_head +
                            "Content-Length: 0\r\nConnection: close\r\n\r\n");
    return;
  }
  if (!options_.user.empty()) {
    const auto auth = req.find(http::field::authorization);
    if (auth == req.end() ||
        std::string(auth->value()) != ntrip::basic_auth(options_.user, options_.password)) {
      ++stats_.refused;
      answer_and_close(s, proto + "401 Unauthorized\r\n" + v2_head +
                              "WWW-Authenticate: Basic realm=\"/" + options_.mount +
                              "\"\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
      return;
    }
  }
  ++stats_.streams;
  s->streaming = true;
  s->out = s->v2 ? "HTTP/1.1 200 OK\r\n" + v2_head + "Server: " + std::string(ntrip::kUserAgent) +
                       "\r\nContent-Type: gnss/data\r\nCache-Control: no-store\r\n"
                       "Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n"
                 : std::string("ICY 200 OK\r\n");
  write(s);
}

std::string NtripCaster::sourcetable() const {
  char pos[64] = "0.00;0.00";
  if (base_) std::snprintf(pos, sizeof pos, "%.2f;%.2f", base_->latitude_deg, base_->longitude_deg);
  // STR;mountpoint;identifier;format;format-details;carrier;nav-system;network;country;
  // latitude;longitude;nmea;solution;generator;compr-encryp;authentication;fee;bitrate;misc
  return "STR;" + options_.mount + ";Aerie relay;RTCM 3;;2;GNSS;Aerie;;" + pos +
         ";0;0;Aerie;none;" + (options_.user.empty() ? "N" : "B") + ";N;0;\r\nENDSOURCETABLE\r\n";
}

void NtripCaster::answer_and_close(const std::shared_ptr<Session>& s, std::string answer) {
  s->closing = true;
  s->out += answer;
  write(s);
}

void NtripCaster::send(std::span<const std::uint8_t> frame) {
  ++stats_.frames;
  if (auto p = ntrip::station_position(frame)) base_ = p;
  std::vector<std::shared_ptr<Session>> slow;
  for (const auto& s : sessions_) {
    if (!s->streaming || s->closing) continue;
    if (s->out.size() + s->sending.size() + frame.size() > options_.max_queued_bytes) {
      slow.push_back(s);
      continue;
    }
    if (s->v2) {
      char size[16];
      std::snprintf(size, sizeof size, "%zX\r\n", frame.size());
      s->out += size;
    }
    s->out.append(reinterpret_cast<const char*>(frame.data()), frame.size());
    if (s->v2) s->out += "\r\n";
    write(s);
  }
  for (const auto& s : slow) {
    ++stats_.dropped_slow;
    error_code ignored;
    spdlog::warn("ntrip caster: dropped client {} of {}: {} bytes behind",
                 s->socket.remote_endpoint(ignored).address().to_string(), options_.url(),
                 s->out.size() + s->sending.size());
    drop(s);
  }
}

void NtripCaster::write(const std::shared_ptr<Session>& s) {
  if (s->writing || !s->socket.is_open()) return;
  if (s->out.empty()) {
    if (s->closing) drop(s);
    return;
  }
  s->writing = true;
  s->sending.swap(s->out);
  s->out.clear();
  asio::async_write(s->socket, asio::buffer(s->sending),
                    guard_.wrap([this, s](const error_code& ec, std::size_t) {
                      s->writing = false;
                      s->sending.clear();
                      if (ec) {
                        drop(s);
                        return;
                      }
                      write(s);
                    }));
}

void NtripCaster::drop(const std::shared_ptr<Session>& s) {
  error_code ignored;
  s->socket.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  s->socket.close(ignored);
  s->streaming = false;
  sessions_.remove(s);
}

std::size_t NtripCaster::streaming_clients() const {
  std::size_t n = 0;
  for (const auto& s : sessions_) n += s->streaming ? 1 : 0;
  return n;
}

}  // namespace aerie
