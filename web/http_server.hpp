// An HTTP/1.1 + WebSocket server on a Boost.Asio io_context (Boost.Beast), the transport of the
// dashboard. It knows nothing of the fleet: requests go to a Handler, and WebSocket clients get
// whatever broadcast() hands out.
//
// Contract:
//   - Single-threaded: every handler, reply and broadcast runs on the thread that runs `io`
//     (the ground station's real-time executor). Nothing here blocks; all I/O is asynchronous.
//   - Requests are read one at a time per connection (keep-alive). A request whose header block
//     exceeds limits.header_bytes is answered 431, a body over limits.body_bytes 413, anything
//     Beast cannot parse 400; the connection is closed after such an answer. A connection silent
//     for limits.idle (between requests or in the middle of one) is closed. At most
//     limits.max_connections connections are open; more are closed as soon as accepted.
//   - A GET of `websocket_path` with an upgrade becomes a WebSocket client (the Handler never
//     sees it). Each client first gets the newest message of every topic broadcast so far, then
//     each newer one. Per client at most one write is in flight; behind it, per topic only the
//     newest message waits (older ones are dropped), so a slow client costs no memory. A client
//     whose write has been in flight for longer than limits.stalled_write is dropped (at the
//     next broadcast); its socket's send buffer is limits.websocket_send_buffer. Messages
//     from clients are read (control frames answered) and discarded; at most 4 KiB each.
//   - Destroying the server closes the listener and every connection; handler replies that
//     arrive later are dropped.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace aerie::web {

using Request = boost::beast::http::request<boost::beast::http::string_body>;
using Response = boost::beast::http::response<boost::beast::http::string_body>;

struct HttpLimits {
  std::size_t header_bytes = 8 * 1024;  // request line and headers
  std::size_t body_bytes = 64 * 1024;
  std::chrono::steady_clock::duration idle = std::chrono::seconds(30);
  std::chrono::steady_clock::duration stalled_write = std::chrono::seconds(2);  // WebSocket
  // The kernel's send buffer of each WebSocket client's socket (SO_SNDBUF; Linux doubles it and
  // stops tuning it). Bounds what a client that stops reading holds, and so how soon its write
  // stalls and it is dropped: without it the kernel grows the buffer to megabytes first.
  std::size_t websocket_send_buffer = 64 * 1024;
  std::size_t max_connections = 256;
};

// The address to listen on, or a listening TCP socket handed down by a parent process (for
// example bound in another network namespace). The server takes ownership of the descriptor.
struct Listen {
  boost::asio::ip::tcp::endpoint endpoint{boost::asio::ip::make_address("127.0.0.1"), 8080};
  int inherited_fd = -1;  // >= 0: use this socket instead of binding `endpoint`
};

// Parses "ADDR:PORT" (numeric IPv4, or [IPv6] in brackets; port 0..65535; 0 picks a free one).
// @throws std::invalid_argument naming the text.
boost::asio::ip::tcp::endpoint parse_endpoint(const std::string& text);

class HttpServer {
 public:
  // Answers the request by calling the function once (on the io thread; later is fine).
  using Reply = std::function<void(Response)>;
  using Handler = std::function<void(const Request&, Reply)>;

  // Binds (or adopts) the listener and starts accepting.
  // @throws std::runtime_error naming the address when it cannot be bound or the inherited
  //         descriptor is not a listening TCP socket.
  // @pre io outlives the server.
  HttpServer(boost::asio::io_context& io, const Listen& listen, std::string websocket_path,
             Handler handler, HttpLimits limits = {});
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Where it listens (the port chosen when 0 was asked for).
  boost::asio::ip::tcp::endpoint local_endpoint() const;

  // Sends `message` (a text frame) on `topic` to every WebSocket client, as described above.
  // Topics are sent in increasing order when several wait.
  void broadcast(int topic, std::shared_ptr<const std::string> message);

  std::size_t connections() const;        // open HTTP and WebSocket connections
  std::size_t websocket_clients() const;  // of which WebSocket
  std::size_t dropped_clients() const;    // WebSocket clients dropped for a stalled write

  struct Core;  // shared with the connections (outlives the server while they close)

 private:
  std::shared_ptr<Core> core_;
};

}  // namespace aerie::web
