#include "web/http_server.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <boost/asio/ip/address.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket.hpp>
#include <charconv>
#include <list>
#include <map>
#include <optional>
#include <stdexcept>

namespace aerie::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using error_code = boost::system::error_code;

namespace {

// What a closed connection needs to be told when the server goes away.
class Connection {
 public:
  virtual ~Connection() = default;
  virtual void close() = 0;
};

class WebSocketSession;

}  // namespace

struct HttpServer::Core {
  Core(asio::io_context& io, std::string path, Handler h, HttpLimits l)
      : acceptor(io), websocket_path(std::move(path)), handler(std::move(h)), limits(l) {}

  tcp::acceptor acceptor;
  std::string websocket_path;
  Handler handler;
  HttpLimits limits;
  bool stopped = false;
  std::size_t open = 0;
  std::size_t dropped = 0;
  std::map<int, std::shared_ptr<const std::string>> latest;  // newest message per topic
  std::list<std::weak_ptr<Connection>> connections;
  std::list<std::weak_ptr<WebSocketSession>> websockets;
};

namespace {

using Core = HttpServer::Core;

// A body of {"error": text}; `text` is one of this file's fixed sentences (no escaping needed).
Response error_response(http::status status, const char* text) {
  Response res{status, 11};
  res.set(http::field::content_type, "application/json");
  res.set(http::field::cache_control, "no-store");
  res.body() = std::string("{\"error\":\"") + text + "\"}";
  res.keep_alive(false);
  res.prepare_payload();
  return res;
}

class WebSocketSession final : public Connection,
                               public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(std::shared_ptr<Core> core, beast::tcp_stream&& stream)
      : core_(std::move(core)), ws_(std::move(stream)) {
    ++core_->open;
  }
  ~WebSocketSession() override { --core_->open; }

  void accept(Request request) {
    beast::get_lowest_layer(ws_).expires_never();
    error_code ignored;  // a socket that refuses the option keeps the kernel's buffer
    beast::get_lowest_layer(ws_).socket().set_option(
        asio::socket_base::send_buffer_size(static_cast<int>(core_->limits.websocket_send_buffer)),
        ignored);
    auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeouts.idle_timeout = core_->limits.idle;
    timeouts.keep_alive_pings = true;  // a peer that answers no ping for `idle` is gone
    ws_.set_option(timeouts);
    ws_.read_message_max(4 * 1024);
    ws_.text(true);
    ws_.async_accept(request, [self = shared_from_this()](error_code ec) { self->on_accept(ec); });
  }

  // The newest message of `topic`, sent after the one in flight.
  void offer(int topic, std::shared_ptr<const std::string> message) {
    if (!open_ || closed_) return;
    if (writing_ &&
        std::chrono::steady_clock::now() - write_started_ > core_->limits.stalled_write) {
      ++core_->dropped;
      close();
      return;
    }
    pending_[topic] = std::move(message);
    flush();
  }

  void close() override {
    if (closed_) return;
    closed_ = true;
    beast::get_lowest_layer(ws_).close();
  }

 private:
  void on_accept(error_code ec) {
    if (ec || core_->stopped) return;
    open_ = true;
    core_->websockets.push_back(weak_from_this());
    pending_ = core_->latest;
    flush();
    read();
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](error_code ec, std::size_t n) {
      if (ec) {
        self->close();
        return;
      }
      self->in_.consume(n);
      self->read();
    });
  }

  void flush() {
    if (writing_ || pending_.empty() || closed_) return;
    const auto first = pending_.begin();
    writing_ = std::move(first->second);
    pending_.erase(first);
    write_started_ = std::chrono::steady_clock::now();
    ws_.async_write(asio::buffer(*writing_),
                    [self = shared_from_this()](error_code ec, std::size_t) {
                      self->writing_.reset();
                      if (ec) {
                        self->close();
                        return;
                      }
                      self->flush();
                    });
  }

  std::shared_ptr<Core> core_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer in_;
  std::map<int, std::shared_ptr<const std::string>> pending_;
  std::shared_ptr<const std::string> writing_;
  std::chrono::steady_clock::time_point write_started_;
  bool open_ = false;
  bool closed_ = false;
};

class HttpSession final : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(std::shared_ptr<Core> core, tcp::socket socket)
      : core_(std::move(core)), stream_(std::move(socket)) {
    ++core_->open;
  }
  ~HttpSession() override { --core_->open; }

  void start() { read(); }

  void close() override {
    if (closed_) return;
    closed_ = true;
    error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(core_->limits.header_bytes));
    parser_->body_limit(core_->limits.body_bytes);
    stream_.expires_after(core_->limits.idle);
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(error_code ec) {
    if (core_->stopped || closed_) return;
    if (ec == http::error::end_of_stream || ec == beast::error::timeout) {
      close();
      return;
    }
    if (ec == http::error::header_limit) {
      write(error_response(http::status::request_header_fields_too_large,
                           "request line and headers too large"));
      return;
    }
    if (ec == http::error::body_limit) {
      write(error_response(http::status::payload_too_large, "request body too large"));
      return;
    }
    if (ec.category() == http::make_error_code(http::error::bad_target).category()) {
      write(error_response(http::status::bad_request, "malformed HTTP request"));
      return;
    }
    if (ec) {
      close();
      return;
    }
    Request request = parser_->release();
    if (websocket::is_upgrade(request)) {
      if (request.target() != core_->websocket_path) {
        write(error_response(http::status::not_found, "no WebSocket at this path"));
        return;
      }
      closed_ = true;  // the stream now belongs to the WebSocket session
      auto ws = std::make_shared<WebSocketSession>(core_, std::move(stream_));
      core_->connections.push_back(ws);
      ws->accept(std::move(request));
      return;
    }
    version_ = request.version();
    keep_alive_ = request.keep_alive();
    core_->handler(request, [self = shared_from_this()](Response response) {
      if (self->core_->stopped || self->closed_) return;
      response.version(self->version_);
      if (!self->keep_alive_) response.keep_alive(false);
      self->write(std::move(response));
    });
  }

  void write(Response response) {
    response_ = std::make_shared<Response>(std::move(response));
    response_->prepare_payload();
    stream_.expires_after(core_->limits.idle);
    http::async_write(stream_, *response_, [self = shared_from_this()](error_code ec, std::size_t) {
      if (ec || self->core_->stopped) {
        self->close();
        return;
      }
      if (!self->response_->keep_alive()) {
        self->linger();
        return;
      }
      self->response_.reset();
      self->read();
    });
  }

  // Closing with unread input would reset the connection and could destroy the answer before
  // the client read it: send FIN, then read and discard what still comes (at most kLingerBytes,
  // for at most kLinger), then close.
  void linger() {
    error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(kLinger);
    drain();
  }

  void drain() {
    stream_.async_read_some(asio::buffer(discard_),
                            [self = shared_from_this()](error_code ec, std::size_t n) {
                              self->drained_ += n;
                              if (ec || self->core_->stopped || self->drained_ > kLingerBytes) {
                                self->close();
                                return;
                              }
                              self->drain();
                            });
  }

  static constexpr auto kLinger = std::chrono::seconds(1);
  static constexpr std::size_t kLingerBytes = 1 << 20;

  std::shared_ptr<Core> core_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::array<char, 4096> discard_{};
  std::size_t drained_ = 0;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<Response> response_;  // alive while it is written
  unsigned version_ = 11;
  bool keep_alive_ = true;
  bool closed_ = false;
};

void accept_next(const std::shared_ptr<Core>& core) {
  core->acceptor.async_accept([core](error_code ec, tcp::socket socket) {
    if (core->stopped) return;
    if (!ec) {
      core->connections.remove_if([](const auto& c) { return c.expired(); });
      if (core->open >= core->limits.max_connections) {
        error_code ignored;
        socket.close(ignored);
      } else {
        auto session = std::make_shared<HttpSession>(core, std::move(socket));
        core->connections.push_back(session);
        session->start();
      }
    }
    // Errors of one accept (a client that reset, no descriptors left) do not stop the listener.
    accept_next(core);
  });
}

}  // namespace

tcp::endpoint parse_endpoint(const std::string& text) {
  const auto bad = [&](const char* why) {
    return std::invalid_argument("'" + text + "' is not ADDR:PORT (" + why + ")");
  };
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw bad("no ':'");
  std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  int port = -1;
  const auto [end, err] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (err != std::errc{} || end != port_text.data() + port_text.size() || port < 0 || port > 65535)
    throw bad("port not in 0..65535");
  error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (ec) throw bad("address not numeric IPv4 or [IPv6]");
  return {address, static_cast<unsigned short>(port)};
}

HttpServer::HttpServer(asio::io_context& io, const Listen& listen, std::string websocket_path,
                       Handler handler, HttpLimits limits)
    : core_(std::make_shared<Core>(io, std::move(websocket_path), std::move(handler), limits)) {
  error_code ec;
  if (listen.inherited_fd >= 0) {
    int accepting = 0, type = 0;
    socklen_t len = sizeof accepting;
    sockaddr_storage address{};
    socklen_t address_len = sizeof address;
    if (::getsockopt(listen.inherited_fd, SOL_SOCKET, SO_ACCEPTCONN, &accepting, &len) != 0 ||
        !accepting ||
        ::getsockopt(listen.inherited_fd, SOL_SOCKET, SO_TYPE, &type, &(len = sizeof type)) != 0 ||
        type != SOCK_STREAM ||
        ::getsockname(listen.inherited_fd, reinterpret_cast<sockaddr*>(&address), &address_len) !=
            0 ||
        (address.ss_family != AF_INET && address.ss_family != AF_INET6)) {
      ::close(listen.inherited_fd);
      throw std::runtime_error("descriptor " + std::to_string(listen.inherited_fd) +
                               " is not a listening TCP socket");
    }
    core_->acceptor.assign(address.ss_family == AF_INET6 ? tcp::v6() : tcp::v4(),
                           listen.inherited_fd, ec);
    if (ec) throw std::runtime_error("cannot adopt the listening socket: " + ec.message());
  } else {
    const std::string where =
        listen.endpoint.address().to_string() + ":" + std::to_string(listen.endpoint.port());
    core_->acceptor.open(listen.endpoint.protocol(), ec);
    if (!ec) core_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) core_->acceptor.bind(listen.endpoint, ec);
    if (!ec) core_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) throw std::runtime_error("cannot listen on " + where + ": " + ec.message());
  }
  accept_next(core_);
}

HttpServer::~HttpServer() {
  core_->stopped = true;
  error_code ec;
  core_->acceptor.close(ec);
  for (const auto& weak : core_->connections)
    if (const auto c = weak.lock()) c->close();
}

tcp::endpoint HttpServer::local_endpoint() const {
  error_code ec;
  return core_->acceptor.local_endpoint(ec);
}

void HttpServer::broadcast(int topic, std::shared_ptr<const std::string> message) {
  core_->latest[topic] = message;
  core_->websockets.remove_if([](const auto& w) { return w.expired(); });
  // offer() may drop a client; copy the list first so its removal cannot disturb the loop.
  std::vector<std::shared_ptr<WebSocketSession>> clients;
  for (const auto& weak : core_->websockets)
    if (auto c = weak.lock()) clients.push_back(std::move(c));
  for (const auto& c : clients) c->offer(topic, message);
}

std::size_t HttpServer::connections() const { return core_->open; }

std::size_t HttpServer::websocket_clients() const {
  std::size_t n = 0;
  for (const auto& weak : core_->websockets) n += weak.expired() ? 0 : 1;
  return n;
}

std::size_t HttpServer::dropped_clients() const { return core_->dropped; }

}  // namespace aerie::web
