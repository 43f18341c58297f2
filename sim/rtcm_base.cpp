#include "sim/rtcm_base.hpp"

#include <spdlog/spdlog.h>
#include <GeographicLib/Geocentric.hpp>
#include <algorithm>
#include <boost/asio/write.hpp>
#include <cmath>
#include <deque>
#include <numbers>

#include "protocol/rtcm3.hpp"

namespace aerie::sim {

namespace asio = boost::asio;
using asio::ip::tcp;

void BitWriter::put(std::uint64_t value, int bits) {
  for (int i = bits - 1; i >= 0; --i) {
    if (bits_ % 8 == 0) buf_.push_back(0);
    if ((value >> i) & 1u) buf_.back() |= static_cast<std::uint8_t>(0x80u >> (bits_ % 8));
    ++bits_;
  }
}

void BitWriter::put_signed(std::int64_t value, int bits) {
  put(static_cast<std::uint64_t>(value) & ((bits == 64) ? ~0ull : ((1ull << bits) - 1)), bits);
}

std::vector<std::uint8_t> BitWriter::bytes() const { return buf_; }

std::uint64_t get_bits(std::span<const std::uint8_t> data, int pos, int bits) {
  std::uint64_t v = 0;
  for (int i = pos; i < pos + bits; ++i)
    v = (v << 1) | ((data[static_cast<std::size_t>(i / 8)] >> (7 - i % 8)) & 1u);
  return v;
}

std::int64_t get_signed_bits(std::span<const std::uint8_t> data, int pos, int bits) {
  const std::uint64_t v = get_bits(data, pos, bits);
  if (bits < 64 && (v >> (bits - 1)) & 1u) return static_cast<std::int64_t>(v - (1ull << bits));
  return static_cast<std::int64_t>(v);
}

Eigen::Vector3d to_ecef(const Geodetic& g) {
  double x = 0, y = 0, z = 0;
  GeographicLib::Geocentric::WGS84().Forward(g.latitude_deg, g.longitude_deg, g.height_m, x, y, z);
  return {x, y, z};
}

std::vector<std::uint8_t> rtcm1005_payload(int station_id, const Eigen::Vector3d& ecef_m) {
  BitWriter w;
  w.put(1005, 12);                                    // DF002 message number
  w.put(static_cast<std::uint64_t>(station_id), 12);  // DF003 reference station id
  w.put(0, 6);                                        // DF021 ITRF realisation year
  w.put(1, 1);                                        // DF022 GPS
  w.put(1, 1);                                        // DF023 GLONASS
  w.put(1, 1);                                        // DF024 Galileo
  w.put(0, 1);                                        // DF141 reference station (not virtual)
  w.put_signed(std::llround(ecef_m.x() * 1e4), 38);   // DF025 ECEF X [0.1 mm]
  w.put(0, 1);                                        // DF142 single receiver oscillator
  w.put(0, 1);                                        // DF001 reserved
  w.put_signed(std::llround(ecef_m.y() * 1e4), 38);   // DF026 ECEF Y [0.1 mm]
  w.put(0, 2);                                        // DF364 quarter cycle indicator
  w.put_signed(std::llround(ecef_m.z() * 1e4), 38);   // DF027 ECEF Z [0.1 mm]
  return w.bytes();
}

RtcmBase::RtcmBase(Geodetic arp, int station_id, double arp_period_s, double observation_period_s,
                   std::uint64_t seed)
    : ecef_(to_ecef(arp)),
      station_id_(station_id),
      arp_period_s_(arp_period_s),
      obs_period_s_(observation_period_s),
      rng_(seed) {}

void RtcmBase::start(Executor& ex) {
  ex_ = &ex;
  arp_timer_ = ex.every(
      from_seconds(arp_period_s_),
      [this] {
        const auto f = rtcm3::build_frame(rtcm1005_payload(station_id_, ecef_));
        emit(f);
      },
      Duration::zero());
  obs_timer_ = ex.every(
      from_seconds(obs_period_s_),
      [this] {
        for (const auto& f : epoch(ex_->now(), false)) emit(f);
      },
      Duration::zero());
}

void RtcmBase::stop() {
  arp_timer_.reset();
  obs_timer_.reset();
}

void RtcmBase::emit(std::span<const std::uint8_t> frame) {
  ++frames_;
  bytes_ += frame.size();
  if (handler_) handler_(frame);
}

std::vector<std::vector<std::uint8_t>> RtcmBase::epoch(Time t, bool with_arp) {
  std::vector<std::vector<std::uint8_t>> out;
  if (with_arp) out.push_back(rtcm3::build_frame(rtcm1005_payload(station_id_, ecef_)));
  out.push_back(rtcm3::build_frame(msm7(1077, t, 10, false)));
  out.push_back(rtcm3::build_frame(msm7(1087, t, 7, false)));
  out.push_back(rtcm3::build_frame(msm7(1097, t, 8, true)));
  return out;
}

// MSM7 (RTCM 10403.3, 3.5.12): header, satellite data, signal data; two signals per satellite.
std::vector<std::uint8_t> RtcmBase::msm7(int type, Time t, int nsat, bool last) {
  constexpr double kC = 299792458.0;
  constexpr double kMsRange = kC * 1e-3;  // [m] light travel in 1 ms
  const double unix_s = to_seconds(t.time_since_epoch());
  BitWriter w;
  w.put(static_cast<std::uint64_t>(type), 12);
  w.put(static_cast<std::uint64_t>(station_id_), 12);
  if (type == 1087) {
    // GLONASS: day of week (3 bits) and ms of the GLONASS day (UTC + 3 h).
    const double glo = unix_s + 3 * 3600;
    const auto day = static_cast<std::uint64_t>(std::floor(glo / 86400) + 4) % 7;
    w.put(day, 3);
    w.put(static_cast<std::uint64_t>(std::fmod(glo, 86400) * 1000) % 86400000, 27);
  } else {
    const double gps = unix_s - 315964800.0 + 18;  // GPS time (18 leap seconds)
    w.put(static_cast<std::uint64_t>(std::fmod(gps, 604800.0) * 1000) % 604800000, 30);
  }
  w.put(last ? 0 : 1, 1);  // DF393 multiple message
  w.put(0, 3);             // DF409 IODS
  w.put(0, 7);             // reserved
  w.put(0, 2);             // DF411 clock steering
  w.put(0, 2);             // DF412 external clock
  w.put(0, 1);             // DF417 divergence-free smoothing
  w.put(0, 3);             // DF418 smoothing interval
  // Satellites: a fixed, plausible set per constellation; signals L1/E1 + L2/L5.
  const int first_prn = type == 1077 ? 2 : type == 1087 ? 1 : 3;
  std::uint64_t sat_mask = 0;
  for (int i = 0; i < nsat; ++i) sat_mask |= 1ull << (63 - (first_prn - 1 + 3 * i));
  w.put(sat_mask, 64);
  // Signal ids: GPS 2 (1C) and 16 (2L); GLONASS 2 (1C) and 8 (2C); Galileo 2 (1C) and 22 (5Q).
  const int sig_b = type == 1077 ? 16 : type == 1087 ? 8 : 22;
  const std::uint32_t sig_mask = (1u << (32 - 2)) | (1u << (32 - sig_b));
  w.put(sig_mask, 32);
  for (int i = 0; i < nsat * 2; ++i) w.put(1, 1);  // cell mask: every satellite, both signals
  std::normal_distribution<double> noise(0, 0.5);
  std::vector<double> range(static_cast<std::size_t>(nsat)), rate(range.size());
  for (int i = 0; i < nsat; ++i) {
    const double ph = 0.7 * i + type;
    range[static_cast<std::size_t>(i)] = 22.0e6 + 2.5e6 * std::sin(ph + unix_s * 1.4e-4);
    rate[static_cast<std::size_t>(i)] = 2.5e6 * 1.4e-4 * std::cos(ph + unix_s * 1.4e-4);
  }
  std::vector<double> rough(range.size());
  for (std::size_t i = 0; i < range.size(); ++i)
    rough[i] = std::round(range[i] / kMsRange * 1024) / 1024;  // [ms] in 2^-10 ms
  for (std::size_t i = 0; i < range.size(); ++i)
    w.put(static_cast<std::uint64_t>(std::floor(rough[i])), 8);  // DF397
  for (std::size_t i = 0; i < range.size(); ++i)
    w.put(type == 1087 ? static_cast<std::uint64_t>(7 + i % 7) : 0, 4);  // extended info
  for (std::size_t i = 0; i < range.size(); ++i)
    w.put(
        static_cast<std::uint64_t>(std::llround((rough[i] - std::floor(rough[i])) * 1024)) & 0x3FF,
        10);  // DF398
  for (std::size_t i = 0; i < range.size(); ++i)
    w.put_signed(std::llround(rate[i]), 14);  // DF399 [m/s]
  const std::size_t ncell = range.size() * 2;
  std::vector<double> fine(ncell), frate(ncell);
  for (std::size_t c = 0; c < ncell; ++c) {
    const std::size_t s = c / 2;
    fine[c] = (range[s] / kMsRange - rough[s]) + noise(rng_) / kMsRange;  // [ms]
    frate[c] = rate[s] - std::llround(rate[s]) + 0.01 * noise(rng_);      // [m/s]
  }
  for (double f : fine) w.put_signed(std::llround(f * std::ldexp(1.0, 29)), 20);  // DF405
  for (double f : fine) w.put_signed(std::llround(f * std::ldexp(1.0, 31)), 24);  // DF406
  for (std::size_t c = 0; c < ncell; ++c) w.put(600, 10);                         // DF407
  for (std::size_t c = 0; c < ncell; ++c) w.put(0, 1);                            // DF420
  for (std::size_t c = 0; c < ncell; ++c)
    w.put(static_cast<std::uint64_t>((c % 2 ? 42 : 46) * 16 + c % 16), 10);  // DF408 [2^-4 dBHz]
  for (double r : frate) w.put_signed(std::llround(r * 1e4), 15);            // DF404 [0.1 mm/s]
  return w.bytes();
}

// --- TCP server ----------------------------------------------------------------------------

struct RtcmTcpServer::Client : std::enable_shared_from_this<RtcmTcpServer::Client> {
  explicit Client(tcp::socket s) : socket(std::move(s)) {}
  tcp::socket socket;
  std::deque<std::vector<std::uint8_t>> queue;
  std::size_t queued = 0;
  bool writing = false;
  bool dead = false;

  void write() {
    if (writing || queue.empty() || dead) return;
    writing = true;
    asio::async_write(
        socket, asio::buffer(queue.front()),
        [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
          self->writing = false;
          if (ec) {
            self->dead = true;
            return;
          }
          self->queued -= self->queue.front().size();
          self->queue.pop_front();
          self->write();
        });
  }
};

RtcmTcpServer::RtcmTcpServer(asio::io_context& io, std::uint16_t port, asio::ip::address address)
    : acceptor_(io, tcp::endpoint(address, port)),
      port_(acceptor_.local_endpoint().port()),
      alive_(std::make_shared<bool>(true)) {
  accept();
}

RtcmTcpServer::~RtcmTcpServer() {
  *alive_ = false;
  boost::system::error_code ec;
  acceptor_.close(ec);
  for (auto& c : clients_) c->socket.close(ec);
}

void RtcmTcpServer::accept() {
  acceptor_.async_accept(
      [this, alive = alive_](const boost::system::error_code& ec, tcp::socket socket) {
        if (!*alive || ec == asio::error::operation_aborted) return;
        if (!ec) {
          socket.set_option(tcp::no_delay(true));
          clients_.push_back(std::make_shared<Client>(std::move(socket)));
          spdlog::info("rtcm base: client connected ({} now)", clients_.size());
        }
        accept();
      });
}

void RtcmTcpServer::send(std::span<const std::uint8_t> frame) {
  clients_.remove_if([](const std::shared_ptr<Client>& c) {
    if (c->dead || c->queued > (1u << 20)) {
      boost::system::error_code ec;
      c->socket.close(ec);
      return true;
    }
    return false;
  });
  for (auto& c : clients_) {
    c->queue.emplace_back(frame.begin(), frame.end());
    c->queued += frame.size();
    c->write();
  }
}

}  // namespace aerie::sim
