// The dashboard under load, on a real ground station and real sockets: 50 WebSocket clients, one
// of which never reads (its receive buffer shrunk to 4 KiB so its socket fills), and 20 GET
// /api/state a second from another thread. Over a 5 s window the fleet view's status loop keeps
// at least half its 5 Hz, every reading client gets at least 5 states a second (the push is
// 10 Hz) and every GET is answered. Counts over a window, not timings of single events. The
// client that never reads is dropped within the window: its socket's send buffer (the server's
// 64 KiB, 128 KiB in the kernel) and receive buffer fill within a second or two of states, its
// write then stays in flight, and the server drops it once that write is older than
// limits.stalled_write (2 s).
#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "tests/web/dashboard_station.hpp"
#include "tests/web/raw_http.hpp"

namespace aerie::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

struct Client {
  explicit Client(asio::io_context& io) : ws(io) {}
  beast::websocket::stream<tcp::socket> ws;
  beast::flat_buffer buffer;
  std::uint64_t states = 0;
  bool failed = false;

  void read() {
    ws.async_read(buffer, [this](beast::error_code ec, std::size_t) {
      if (ec) {
        failed = true;
        return;
      }
      if (beast::buffers_to_string(buffer.data()).find("\"type\":\"state\"") != std::string::npos)
        ++states;
      buffer.consume(buffer.size());
      read();
    });
  }
};

TEST(DashboardLoad, FiftyClientsOneStuckAndTwentyStateRequestsASecond) {
  test::Station s;
  const tcp::endpoint at(asio::ip::make_address("127.0.0.1"), s.port());
  asio::io_context io;
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 50; ++i) {
    auto c = std::make_unique<Client>(io);
    if (i == 0) {
      c->ws.next_layer().open(tcp::v4());
      c->ws.next_layer().set_option(asio::socket_base::receive_buffer_size(4096));
    }
    c->ws.next_layer().connect(at);
    c->ws.handshake("127.0.0.1", "/ws");
    if (i > 0) c->read();  // client 0 never reads
    clients.push_back(std::move(c));
  }
  std::atomic<bool> stop{false};
  std::atomic<int> gets{0}, answered{0};
  std::thread getter([&] {
    auto next = std::chrono::steady_clock::now();
    while (!stop) {
      const auto a = test::raw_exchange(s.port(), test::http_request("GET", "/api/state"));
      ++gets;
      if (a.status() == 200 && a.body().find("\"mavs\"") != std::string::npos) ++answered;
      next += 50ms;  // 20 a second
      std::this_thread::sleep_until(next);
    }
  });
  io.run_for(1s);  // every client connected and served once before the window
  std::vector<std::uint64_t> before;
  for (const auto& c : clients) before.push_back(c->states);
  const std::uint64_t version0 = s.snapshot_version();
  const std::size_t dropped0 = s.dropped_clients();
  const int gets0 = gets;
  const auto t0 = std::chrono::steady_clock::now();
  io.run_for(5s);
  const double window =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::uint64_t version1 = s.snapshot_version();
  const int gets1 = gets;
  stop = true;
  getter.join();

  const double status_hz = static_cast<double>(version1 - version0) / window;
  EXPECT_GE(status_hz, 2.5) << "the fleet view's 5 Hz status loop";
  double slowest = 1e9;
  for (std::size_t i = 1; i < clients.size(); ++i) {
    EXPECT_FALSE(clients[i]->failed) << "client " << i;
    slowest = std::min(slowest, static_cast<double>(clients[i]->states - before[i]) / window);
  }
  EXPECT_GE(slowest, 5.0) << "states per second of the slowest reading client";
  EXPECT_GE(gets1 - gets0, static_cast<int>(window * 20 / 2)) << "GET /api/state requests made";
  EXPECT_EQ(answered.load(), gets.load());
  EXPECT_EQ(s.dropped_clients(), 1u) << "the client that never reads is dropped";
  EXPECT_EQ(s.websocket_clients(), clients.size() - 1) << "and only that one";
  std::printf(
      "window %.2f s: status loop %.1f Hz, slowest reading client %.1f states/s, %d GET in "
      "the window (%d answered in all), %zu dropped (%zu before the window)\n",
      window, status_hz, slowest, gets1 - gets0, answered.load(), s.dropped_clients(), dropped0);
}

}  // namespace
}  // namespace aerie::web
