// RTK correction relay costs: the framer's throughput (Google Benchmark, MB/s), then the relay's
// latency from a frame written into its TCP input to the frame out on each link, on loopback,
// with RTKLIB's str2str relaying the same frames in the same run when it is installed, and a
// direct TCP connection as the floor.
//
// As root the process first moves into a network namespace of its own (lo only, multicast routed
// on it), so the UDP broadcast and LCM udpm traffic never leave it; otherwise the UDP link goes
// to 127.0.0.1 and LCM is not measured.
//
//   rtcm_bench [google benchmark flags] [--frames=N] [--no-latency] [--no-lcm]
// --no-lcm puts the relay on an in-process bus, to tell LCM's share of the latency.
#include <benchmark/benchmark.h>
#include <signal.h>

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "groundstation/rtcm_relay.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/rtcm3.hpp"
#include "protocol/simulation_keys.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;
using Clock = std::chrono::steady_clock;

Bytes capture(const std::string& name) {
  const std::string path = std::string(AERIE_SOURCE_DIR) + "/tests/data/rtcm/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    std::exit(1);
  }
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

std::vector<Bytes> frames_of(const Bytes& stream) {
  std::vector<Bytes> out;
  aerie::rtcm3::Framer f;
  const auto keep = [&](std::span<const std::uint8_t> s) { out.emplace_back(s.begin(), s.end()); };
  f.feed(stream, keep);
  f.finish(keep);
  return out;
}

// ---- framer throughput ------------------------------------------------------------------

void BM_Crc24q(benchmark::State& state) {
  const Bytes data = capture("bend_rtcm32.rtcm3");
  for (auto _ : state) benchmark::DoNotOptimize(aerie::rtcm3::crc24q(data));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Crc24q);

// The real capture (192 frames, 344 bytes of garbage) fed in chunks of range(0) bytes.
void BM_Framer(benchmark::State& state) {
  const Bytes data = capture("bend_rtcm32.rtcm3");
  const auto chunk = static_cast<std::size_t>(state.range(0));
  aerie::rtcm3::Framer framer;
  std::size_t frames = 0;
  const aerie::rtcm3::Framer::FrameHandler count = [&](std::span<const std::uint8_t>) { ++frames; };
  for (auto _ : state) {
    for (std::size_t i = 0; i < data.size(); i += chunk) {
      framer.feed(std::span(data).subspan(i, std::min(chunk, data.size() - i)), count);
    }
  }
  benchmark::DoNotOptimize(frames);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Framer)->Arg(64)->Arg(1460)->Arg(65536);

// Worst case for resynchronisation: every byte a false preamble with a valid-looking header.
void BM_FramerAllFalsePreambles(benchmark::State& state) {
  Bytes data(64 * 1024);
  for (std::size_t i = 0; i < data.size(); i += 3) {
    data[i] = aerie::rtcm3::kPreamble;
    if (i + 1 < data.size()) data[i + 1] = 0x00;
    if (i + 2 < data.size()) data[i + 2] = 0x20;
  }
  aerie::rtcm3::Framer framer;
  const aerie::rtcm3::Framer::FrameHandler none = [](std::span<const std::uint8_t>) {};
  for (auto _ : state) framer.feed(data, none);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_FramerAllFalsePreambles);

// ---- latency -----------------------------------------------------------------------------

// The base receiver: a TCP server on 127.0.0.1 that, once `gate()` holds, writes one frame at a
// time with seeded random gaps (5..15 ms, so nothing locks to a consumer's cycle) and notes
// when each was written.
class Base {
 public:
  Base(asio::io_context& io, const std::vector<Bytes>& frames, std::uint32_t seed)
      : acceptor_(io, asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0)),
        socket_(io),
        timer_(io),
        frames_(frames),
        rng_(seed) {
    acceptor_.async_accept(socket_, [this](const boost::system::error_code& ec) {
      if (ec) return;
      socket_.set_option(asio::ip::tcp::no_delay(true));
      tick();
    });
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  std::function<bool()> gate = [] { return true; };
  std::vector<Clock::time_point> sent;

 private:
  void tick() {
    std::uniform_int_distribution<int> gap_us(5000, 15000);
    timer_.expires_after(std::chrono::microseconds(gap_us(rng_)));
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || sent.size() >= frames_.size()) return;
      if (gate()) {
        const Bytes& f = frames_[sent.size()];
        sent.push_back(Clock::now());
        boost::system::error_code wec;
        asio::write(socket_, asio::buffer(f), wec);
        if (wec) return;
      }
      tick();
    });
  }
  asio::ip::tcp::acceptor acceptor_;
  asio::ip::tcp::socket socket_;
  asio::steady_timer timer_;
  const std::vector<Bytes>& frames_;
  std::mt19937 rng_;
};

// A TCP client that frames what it reads and notes when each frame arrived (str2str's output,
// or the base directly). Retries the connection every 20 ms until it is accepted.
class StreamClient {
 public:
  StreamClient(asio::io_context& io, std::uint16_t port)
      : socket_(io), timer_(io), ep_(asio::ip::make_address("127.0.0.1"), port) {
    connect();
  }
  std::optional<Clock::time_point> connected_at;
  std::vector<Clock::time_point> received;

 private:
  void connect() {
    socket_.async_connect(ep_, [this](const boost::system::error_code& ec) {
      if (ec) {
        socket_.close();
        timer_.expires_after(20ms);
        timer_.async_wait([this](const boost::system::error_code& tec) {
          if (!tec) connect();
        });
        return;
      }
      socket_.set_option(asio::ip::tcp::no_delay(true));
      connected_at = Clock::now();
      read();
    });
  }
  void read() {
    socket_.async_read_some(
        asio::buffer(buf_), [this](const boost::system::error_code& ec, std::size_t n) {
          if (ec) return;
          const auto now = Clock::now();
          framer_.feed(std::span(buf_.data(), n),
                       [&](std::span<const std::uint8_t>) { received.push_back(now); });
          read();
        });
  }
  asio::ip::tcp::socket socket_;
  asio::steady_timer timer_;
  asio::ip::tcp::endpoint ep_;
  std::array<std::uint8_t, 65536> buf_{};
  aerie::rtcm3::Framer framer_;
};

struct Figures {
  std::string what;
  std::size_t n = 0;
  std::size_t expected = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;
};

Figures figures(std::string what, const std::vector<Clock::time_point>& sent,
                const std::vector<std::optional<Clock::time_point>>& got) {
  std::vector<double> us;
  for (std::size_t i = 0; i < sent.size() && i < got.size(); ++i) {
    if (got[i]) us.push_back(std::chrono::duration<double, std::micro>(*got[i] - sent[i]).count());
  }
  Figures f{std::move(what), us.size(), sent.size()};
  if (us.empty()) return f;
  std::sort(us.begin(), us.end());
  const auto pct = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(us.size()))) - 1;
    return us[std::min(k, us.size() - 1)];
  };
  f.p50_us = pct(0.50);
  f.p99_us = pct(0.99);
  f.max_us = us.back();
  return f;
}

std::vector<std::optional<Clock::time_point>> as_optional(const std::vector<Clock::time_point>& v) {
  return {v.begin(), v.end()};
}

void run_until(aerie::RealtimeExecutor& ex, const std::function<bool()>& done,
               aerie::Duration timeout) {
  auto check = ex.every(5ms, [&] {
    if (done()) ex.stop();
  });
  ex.run_for(timeout);
}

// Base -> client, no relay: the loopback and event-loop floor.
Figures direct_tcp(const std::vector<Bytes>& frames) {
  aerie::RealtimeExecutor ex;
  Base base(ex.io_context(), frames, 21);
  StreamClient client(ex.io_context(), base.port());
  run_until(
      ex, [&] { return client.received.size() >= frames.size(); }, 120s);
  return figures("direct TCP (floor)", base.sent, as_optional(client.received));
}

// The LCM udpm transport alone: the same rtcm_t messages, published straight on the bus at the
// base's pacing and received in this process. What the relay -> LCM figure costs beyond this is
// the relay's own share.
Figures lcm_floor(const std::vector<Bytes>& frames) {
  aerie::RealtimeExecutor ex;
  aerie::LcmBus lcm(aerie::test::udpm_url(7791));
  lcm.attach(ex);
  aerie::Publisher<aerie_msgs::rtcm_t> pub(lcm, ex, std::string(aerie::channels::kRtcm), 1000);
  std::vector<Clock::time_point> sent;
  std::vector<std::optional<Clock::time_point>> got(frames.size());
  std::size_t n = 0;
  auto sub = aerie::subscribe<aerie_msgs::rtcm_t>(
      lcm, std::string(aerie::channels::kRtcm), [&](const aerie_msgs::rtcm_t& m, std::string_view) {
        const auto i = static_cast<std::size_t>(m.relay_seq - 1);
        if (i < got.size() && !got[i]) got[i] = Clock::now(), ++n;
      });
  std::mt19937 rng(21);
  asio::steady_timer timer(ex.io_context());
  std::function<void()> tick = [&] {
    std::uniform_int_distribution<int> gap_us(5000, 15000);
    timer.expires_after(std::chrono::microseconds(gap_us(rng)));
    timer.async_wait([&](const boost::system::error_code& ec) {
      if (ec || sent.size() >= frames.size()) return;
      aerie_msgs::rtcm_t m{};
      m.relay_seq = static_cast<std::int64_t>(sent.size()) + 1;
      m.frame = frames[sent.size()];
      m.length = static_cast<std::int32_t>(m.frame.size());
      sent.push_back(Clock::now());
      pub.publish(m);
      tick();
    });
  };
  tick();
  run_until(
      ex, [&] { return n >= frames.size(); }, 120s);
  return figures("LCM udpm alone (floor)", sent, got);
}

// Base -> relay (tcp source) -> UDP link and LCM, received in this process.
std::vector<Figures> relay(const std::vector<Bytes>& frames, bool udpm, bool isolated) {
  aerie::RealtimeExecutor ex;
  std::unique_ptr<aerie::Bus> bus;
  if (udpm) {
    auto lcm = std::make_unique<aerie::LcmBus>(aerie::test::udpm_url(7790));
    lcm->attach(ex);
    bus = std::move(lcm);
  } else {
    bus = std::make_unique<aerie::InProcessBus>(ex);
  }
  std::vector<std::optional<Clock::time_point>> lcm_at(frames.size()), udp_at(frames.size());
  std::size_t lcm_n = 0, udp_n = 0;
  auto sub = aerie::subscribe<aerie_msgs::rtcm_t>(
      *bus, std::string(aerie::channels::kRtcm),
      [&](const aerie_msgs::rtcm_t& m, std::string_view) {
        const auto i = static_cast<std::size_t>(m.relay_seq - 1);
        if (i < lcm_at.size() && !lcm_at[i]) lcm_at[i] = Clock::now(), ++lcm_n;
      });
  asio::ip::udp::socket rx(ex.io_context(),
                           asio::ip::udp::endpoint(asio::ip::address_v4::any(), 0));
  std::array<std::uint8_t, 4096> buf{};
  std::function<void()> receive = [&] {
    rx.async_receive(asio::buffer(buf), [&](const boost::system::error_code& ec, std::size_t n) {
      if (ec) return;
      const auto now = Clock::now();
      if (auto m = aerie::decode<aerie_msgs::rtcm_t>(std::span(buf.data(), n))) {
        const auto i = static_cast<std::size_t>(m->relay_seq - 1);
        if (i < udp_at.size() && !udp_at[i]) udp_at[i] = now, ++udp_n;
      }
      receive();
    });
  };
  receive();

  Base base(ex.io_context(), frames, 21);
  aerie::RtcmRelayOptions o;
  o.source = aerie::RtcmSource::parse("tcp://127.0.0.1:" + std::to_string(base.port()));
  o.udp_address = isolated ? "127.255.255.255" : "127.0.0.1";
  o.udp_port = rx.local_endpoint().port();
  const aerie::Signer signer(aerie_msgs::header_t::GROUND_STATION,
                             aerie::simulation_key(aerie_msgs::header_t::GROUND_STATION));
  aerie::RtcmRelay relay(*bus, ex, signer, o);
  std::optional<Clock::time_point> connected;
  base.gate = [&] {
    if (relay.health().source.state != aerie::RtcmSourceState::kConnected) return false;
    if (!connected) connected = Clock::now();
    return Clock::now() - *connected > 100ms;
  };
  run_until(
      ex, [&] { return udp_n >= frames.size() && (lcm_n >= frames.size() || !udpm); }, 120s);
  std::vector<Figures> out;
  out.push_back(figures(std::string("aerie relay -> UDP ") + (isolated ? "broadcast" : "unicast"),
                        base.sent, udp_at));
  if (udpm) out.push_back(figures("aerie relay -> LCM udpm", base.sent, lcm_at));
  return out;
}

// Base -> str2str (tcpcli in, tcpsvr out) -> client.
std::optional<Figures> str2str(const std::vector<Bytes>& frames, const std::string& exe) {
  aerie::RealtimeExecutor ex;
  Base base(ex.io_context(), frames, 21);
  std::uint16_t out_port = 0;
  {
    asio::ip::tcp::acceptor probe(ex.io_context(),
                                  asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
    out_port = probe.local_endpoint().port();
  }
  aerie::ChildProcess child({exe, "-in", "tcpcli://127.0.0.1:" + std::to_string(base.port()),
                             "-out", "tcpsvr://:" + std::to_string(out_port)});
  StreamClient client(ex.io_context(), out_port);
  base.gate = [&] { return client.connected_at && Clock::now() - *client.connected_at > 500ms; };
  run_until(
      ex, [&] { return client.received.size() >= frames.size(); }, 120s);
  child.signal(SIGINT);
  child.wait_for(2s);
  return figures("RTKLIB str2str", base.sent, as_optional(client.received));
}

void print(const Figures& f) {
  std::printf("  %-30s %5zu/%-5zu p50 %8.1f us   p99 %8.1f us   max %8.1f us\n", f.what.c_str(),
              f.n, f.expected, f.p50_us, f.p99_us, f.max_us);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n_frames = 600;
  bool latency = true;
  bool use_lcm = true;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--frames=", 9) == 0) {
      n_frames = std::stoul(argv[i] + 9);
    } else if (std::strcmp(argv[i], "--no-lcm") == 0) {
      use_lcm = false;
    } else if (std::strcmp(argv[i], "--no-latency") == 0) {
      latency = false;
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!latency) return 0;

  // Isolate before any socket is opened (see the header comment).
  const std::string why = aerie::test::prepare_udpm();
  if (!why.empty()) std::printf("LCM udpm not measured: %s\n", why.c_str());
  const bool udpm = why.empty() && use_lcm;

  const auto all = frames_of(capture("bend_rtcm32.rtcm3"));
  std::vector<Bytes> frames;
  for (std::size_t i = 0; i < n_frames; ++i) frames.push_back(all[i % all.size()]);

  std::printf(
      "\nlatency, frame written into TCP -> frame out, %zu frames of bend_rtcm32 (%zu-%zu B), "
      "5-15 ms apart, loopback\n",
      frames.size(),
      std::min_element(all.begin(), all.end(), [](auto& a, auto& b) { return a.size() < b.size(); })
          ->size(),
      std::max_element(all.begin(), all.end(), [](auto& a, auto& b) {
        return a.size() < b.size();
      })->size());
  const Figures floor = direct_tcp(frames);
  print(floor);
  if (udpm) print(lcm_floor(frames));
  const auto ours = relay(frames, udpm, why.empty());
  for (const auto& f : ours) print(f);
  const std::string exe = STR2STR;
  if (exe.empty() || !std::filesystem::exists(exe)) {
    std::printf("  str2str not installed (apt-get install rtklib): no comparison\n");
    return 0;
  }
  if (const auto theirs = str2str(frames, exe)) {
    print(*theirs);
    const Figures& udp = ours.front();
    if (udp.p50_us > 0 && udp.p99_us > 0) {
      std::printf("  str2str / aerie relay (UDP):   p50 %.1fx   p99 %.1fx\n",
                  theirs->p50_us / udp.p50_us, theirs->p99_us / udp.p99_us);
    }
  }
  return 0;
}
