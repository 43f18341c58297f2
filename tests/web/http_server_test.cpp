// The HTTP + WebSocket transport on a real socket: malformed requests, oversized headers and
// bodies, idle connections and unknown upgrade paths get their 4xx (or are cut) and the server
// keeps serving; WebSocket clients get the newest message per topic, and a client that stops
// reading is dropped while the others go on.
#include "web/http_server.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>

#include <boost/asio/connect.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <future>
#include <thread>

#include "protocol/realtime_executor.hpp"
#include "tests/web/raw_http.hpp"

namespace aerie::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using test::http_request;
using test::raw_exchange;

// The server under test on its own executor thread; the test is the client.
class Served {
 public:
  explicit Served(HttpLimits limits = {}) {
    Listen listen;
    listen.endpoint = tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
    server_ = std::make_unique<HttpServer>(
        ex_.io_context(), listen, "/ws",
        [](const Request& req, HttpServer::Reply reply) {
          Response res{http::status::ok, 11};
          if (req.target() == "/echo") {
            res.body() = req.body();
          } else if (req.target() == "/hello") {
            res.body() = "hi";
          } else {
            res.result(http::status::not_found);
            res.body() = "{\"error\":\"no such route\"}";
          }
          reply(std::move(res));
        },
        limits);
    port_ = server_->local_endpoint().port();
    thread_ = std::thread([this] { ex_.run(); });
  }
  ~Served() {
    ex_.stop();
    thread_.join();
  }
  std::uint16_t port() const { return port_; }

  // Runs `f` on the server's thread and returns its result.
  template <class F>
  auto on_server(F f) {
    std::promise<decltype(f(*server_))> done;
    auto result = done.get_future();
    ex_.post([&] { done.set_value(f(*server_)); });
    return result.get();
  }

 private:
  RealtimeExecutor ex_;
  std::unique_ptr<HttpServer> server_;
  std::uint16_t port_ = 0;
  std::thread thread_;
};

void expect_still_serving(std::uint16_t port) {
  const auto a = raw_exchange(port, http_request("GET", "/hello"));
  EXPECT_EQ(a.status(), 200) << a.bytes;
  EXPECT_EQ(a.body(), "hi");
}

TEST(HttpServer, ServesAndEchoes) {
  Served s;
  expect_still_serving(s.port());
  const auto a = raw_exchange(s.port(), http_request("POST", "/echo", "{\"x\":1}"));
  EXPECT_EQ(a.status(), 200);
  EXPECT_EQ(a.body(), "{\"x\":1}");
  EXPECT_TRUE(a.closed);  // Connection: close honoured
}

TEST(HttpServer, MalformedRequestsGet400AndTheServerKeepsServing) {
  Served s;
  const std::vector<std::string> bad = {
      "GARBAGE\r\n\r\n",
      "GET\r\n\r\n",
      "GET / HTTP/1.1 extra\r\n\r\n",
      std::string("\x00\x01\x02\x03\r\n\r\n", 8),
      "GET / HTTP/1.1\r\nHost: x\r\nthis line has no colon\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: twelve\r\n\r\n",
      "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nContent-Length: 7\r\n\r\nabcde",
      "POST /echo HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n",
      "GET / FTP/1.0\r\n\r\n",
  };
  for (const std::string& request : bad) {
    const auto a = raw_exchange(s.port(), request);
    EXPECT_EQ(a.status(), 400) << "request: " << request << "\nanswer: " << a.bytes;
    EXPECT_NE(a.body().find("\"error\""), std::string::npos) << a.bytes;
    EXPECT_TRUE(a.closed);
    expect_still_serving(s.port());
  }
}

TEST(HttpServer, HugeHeadersGet431) {
  Served s;
  const auto long_header = raw_exchange(
      s.port(), http_request("GET", "/hello", "", "X-Filler: " + std::string(20000, 'a') + "\r\n"));
  EXPECT_EQ(long_header.status(), 431) << long_header.bytes.substr(0, 200);
  std::string many;
  for (int i = 0; i < 2000; ++i) many += "X-H" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(raw_exchange(s.port(), http_request("GET", "/hello", "", many)).status(), 431);
  EXPECT_EQ(raw_exchange(s.port(), http_request("GET", "/" + std::string(16000, 'p'))).status(),
            431);
  expect_still_serving(s.port());
}

TEST(HttpServer, OversizedBodiesGet413) {
  HttpLimits limits;
  limits.body_bytes = 1024;
  Served s(limits);
  EXPECT_EQ(raw_exchange(s.port(), http_request("POST", "/echo", std::string(5000, 'b'))).status(),
            413);
  // Announced, not sent: refused from the header alone.
  EXPECT_EQ(raw_exchange(s.port(),
                         "POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999\r\n\r\n")
                .status(),
            413);
  const auto fits = raw_exchange(s.port(), http_request("POST", "/echo", std::string(1000, 'b')));
  EXPECT_EQ(fits.status(), 200);
  EXPECT_EQ(fits.body().size(), 1000u);
}

TEST(HttpServer, IdleAndUnfinishedRequestsAreCut) {
  HttpLimits limits;
  limits.idle = std::chrono::milliseconds(200);
  Served s(limits);
  const auto silent = raw_exchange(s.port(), "", 10);
  EXPECT_TRUE(silent.closed);
  EXPECT_FALSE(silent.timed_out);
  const auto unfinished = raw_exchange(s.port(), "GET /hello HTTP/1.1\r\nHost: x\r\n", 10);
  EXPECT_TRUE(unfinished.closed);
  EXPECT_EQ(unfinished.status(), 0);
  expect_still_serving(s.port());
}

TEST(HttpServer, ConnectionsBeyondTheLimitAreClosed) {
  HttpLimits limits;
  limits.max_connections = 2;
  Served s(limits);
  asio::io_context io;
  tcp::socket a(io), b(io);
  a.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), s.port()));
  b.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), s.port()));
  // Both accepted before the third arrives.
  while (s.on_server([](HttpServer& h) { return h.connections(); }) < 2) std::this_thread::yield();
  EXPECT_TRUE(raw_exchange(s.port(), http_request("GET", "/hello")).closed);
  EXPECT_EQ(raw_exchange(s.port(), http_request("GET", "/hello")).status(), 0);
  a.close();
  b.close();
  while (s.on_server([](HttpServer& h) { return h.connections(); }) > 0) std::this_thread::yield();
  expect_still_serving(s.port());
}

TEST(HttpServer, UpgradeElsewhereThanTheWebSocketPathIs404) {
  Served s;
  const auto a = raw_exchange(
      s.port(),
      "GET /other HTTP/1.1\r\nHost: x\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n"
      "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n");
  EXPECT_EQ(a.status(), 404);
  expect_still_serving(s.port());
}

using WsClient = beast::websocket::stream<tcp::socket>;

std::unique_ptr<WsClient> ws_connect(asio::io_context& io, std::uint16_t port) {
  auto ws = std::make_unique<WsClient>(io);
  ws->next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  ws->handshake("127.0.0.1", "/ws");
  return ws;
}

std::string ws_read(WsClient& ws) {
  beast::flat_buffer b;
  ws.read(b);
  return beast::buffers_to_string(b.data());
}

TEST(HttpServer, WebSocketClientsGetTheNewestMessagePerTopic) {
  Served s;
  s.on_server([](HttpServer& h) {
    h.broadcast(1, std::make_shared<const std::string>("state-old"));
    h.broadcast(0, std::make_shared<const std::string>("plan"));
    h.broadcast(1, std::make_shared<const std::string>("state-new"));
    return 0;
  });
  asio::io_context io;
  auto ws = ws_connect(io, s.port());
  EXPECT_EQ(ws_read(*ws), "plan");  // lower topic first
  EXPECT_EQ(ws_read(*ws), "state-new");
  while (s.on_server([](HttpServer& h) { return h.websocket_clients(); }) < 1)
    std::this_thread::yield();
  s.on_server([](HttpServer& h) {
    h.broadcast(1, std::make_shared<const std::string>("state-3"));
    return 0;
  });
  EXPECT_EQ(ws_read(*ws), "state-3");
  expect_still_serving(s.port());
}

TEST(HttpServer, AClientThatStopsReadingIsDroppedAndTheOthersGoOn) {
  HttpLimits limits;
  limits.stalled_write = std::chrono::milliseconds(200);
  Served s(limits);
  asio::io_context io;
  auto stuck = ws_connect(io, s.port());
  const int small = 4096;
  ::setsockopt(stuck->next_layer().native_handle(), SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  auto good = ws_connect(io, s.port());
  while (s.on_server([](HttpServer& h) { return h.websocket_clients(); }) < 2)
    std::this_thread::yield();
  const auto big = std::make_shared<const std::string>(1 << 20, 'x');
  // Broadcast until the stuck client is dropped (bounded: 400 rounds), the good one reading all.
  int rounds = 0;
  for (; rounds < 400; ++rounds) {
    const std::size_t dropped = s.on_server([&](HttpServer& h) {
      h.broadcast(1, big);
      return h.dropped_clients();
    });
    if (dropped > 0) break;
    EXPECT_EQ(ws_read(*good).size(), big->size());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // let the stuck write stall
  }
  EXPECT_LT(rounds, 400) << "the client that never reads was not dropped";
  s.on_server([](HttpServer& h) {
    h.broadcast(1, std::make_shared<const std::string>("after"));
    return 0;
  });
  // The good client may still have the last big message queued before "after".
  std::string m = ws_read(*good);
  if (m != "after") m = ws_read(*good);
  EXPECT_EQ(m, "after");
  EXPECT_EQ(s.on_server([](HttpServer& h) { return h.dropped_clients(); }), 1u);
}

}  // namespace
}  // namespace aerie::web
