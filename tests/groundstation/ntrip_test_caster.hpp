// A scripted NTRIP caster for the relay's client tests: on 127.0.0.1 (any port), connection i
// gets answers[i] (head and body, sent in seeded random chunks of at most max_chunk bytes, one
// per millisecond), then is closed, or held open when `hold`. What each client sent (its
// request, then its GGA sentences) is kept per connection. Connections beyond the scripts get
// nothing and are held.
#pragma once

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace aerie::rtcm_test {

class ScriptedCaster {
 public:
  ScriptedCaster(boost::asio::io_context& io, std::vector<std::string> answers, bool hold,
                 std::uint32_t seed)
      : io_(io),
        acceptor_(io, {boost::asio::ip::make_address("127.0.0.1"), 0}),
        answers_(std::move(answers)),
        hold_(hold),
        rng_(seed) {
    accept();
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  // What client i sent, in order.
  const std::vector<std::string>& received() const { return received_; }
  std::size_t max_chunk = 700;

  // The body as NTRIP 2 chunks of seeded random sizes.
  static std::string chunked(const std::string& body, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> size(1, 900);
    std::string out;
    for (std::size_t at = 0; at < body.size();) {
      const std::size_t n = std::min(size(rng), body.size() - at);
      char head[16];
      std::snprintf(head, sizeof head, "%zx\r\n", n);
      out += head + body.substr(at, n) + "\r\n";
      at += n;
    }
    return out;
  }

 private:
  struct Conn {
    explicit Conn(boost::asio::io_context& io) : socket(io), timer(io) {}
    boost::asio::ip::tcp::socket socket;
    boost::asio::steady_timer timer;
    std::string data;
    std::size_t sent = 0, index = 0;
    std::array<char, 4096> buf{};
  };

  void accept() {
    acceptor_.async_accept(
        [this](const boost::system::error_code& ec, boost::asio::ip::tcp::socket s) {
          if (ec) return;
          auto c = std::make_shared<Conn>(io_);
          c->socket = std::move(s);
          c->index = received_.size();
          received_.emplace_back();
          if (c->index < answers_.size()) c->data = answers_[c->index];
          conns_.push_back(c);
          read(c);
          send(c);
          accept();
        });
  }

  void read(const std::shared_ptr<Conn>& c) {
    c->socket.async_read_some(boost::asio::buffer(c->buf),
                              [this, c](const boost::system::error_code& ec, std::size_t n) {
                                if (ec) return;
                                received_[c->index].append(c->buf.data(), n);
                                read(c);
                              });
  }

  void send(const std::shared_ptr<Conn>& c) {
    c->timer.expires_after(std::chrono::milliseconds(1));
    c->timer.async_wait([this, c](const boost::system::error_code& ec) {
      if (ec || !c->socket.is_open()) return;
      if (c->sent >= c->data.size()) {
        if (!hold_ && c->index < answers_.size()) c->socket.close();
        return;
      }
      std::uniform_int_distribution<std::size_t> size(1, max_chunk);
      const std::size_t n = std::min(size(rng_), c->data.size() - c->sent);
      boost::system::error_code wec;
      boost::asio::write(c->socket, boost::asio::buffer(c->data.data() + c->sent, n), wec);
      if (wec) return;
      c->sent += n;
      send(c);
    });
  }

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::vector<std::string> answers_;
  bool hold_;
  std::mt19937 rng_;
  std::vector<std::string> received_;
  std::vector<std::shared_ptr<Conn>> conns_;
};

}  // namespace aerie::rtcm_test
