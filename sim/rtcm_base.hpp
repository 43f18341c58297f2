// The simulated RTK base receiver: emits a real RTCM 3 stream (0xD3 frames with CRC-24Q from
// protocol/rtcm3.hpp): message 1005 (stationary antenna reference point, ECEF) every
// arp_period_s, and MSM7 observations (1077 GPS, 1087 GLONASS, 1097 Galileo) every
// observation_period_s, about 0.8 kB/s in all. The observations have a plausible header,
// satellite and signal masks and ranges; they are not a physically exact constellation.
// Frames go to a callback (lockstep) and, in real time, to every client of a TCP server
// (RtcmTcpServer, on 127.0.0.1 unless told otherwise), as a real base behind str2str would serve
// them.
#pragma once

#include <Eigen/Core>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "protocol/executor.hpp"
#include "protocol/geodesy.hpp"

namespace aerie::sim {

// MSB-first bit writer for RTCM payloads.
class BitWriter {
 public:
  void put(std::uint64_t value, int bits);        // unsigned, low `bits` bits of value
  void put_signed(std::int64_t value, int bits);  // two's complement
  std::vector<std::uint8_t> bytes() const;        // padded with zero bits to whole bytes
  int bit_count() const { return bits_; }

 private:
  std::vector<std::uint8_t> buf_;
  int bits_ = 0;
};

// MSB-first bit reader (tests decode 1005 with it).
std::uint64_t get_bits(std::span<const std::uint8_t> data, int pos, int bits);
std::int64_t get_signed_bits(std::span<const std::uint8_t> data, int pos, int bits);

// [m] WGS84 ECEF of a geodetic position.
Eigen::Vector3d to_ecef(const Geodetic& g);

// The payload of a 1005 message (no framing): station id, ITRF year 0, GPS/GLONASS/Galileo
// indicators set, reference station, ECEF X/Y/Z in 0.1 mm as 38-bit signed fields.
std::vector<std::uint8_t> rtcm1005_payload(int station_id, const Eigen::Vector3d& ecef_m);

class RtcmBase {
 public:
  using FrameHandler = std::function<void(std::span<const std::uint8_t> frame)>;

  RtcmBase(Geodetic arp, int station_id, double arp_period_s, double observation_period_s,
           std::uint64_t seed);

  // Emits frames on `ex` timers from now on (the first 1005 and observations at once).
  void start(Executor& ex);
  void stop();
  void on_frame(FrameHandler h) { handler_ = std::move(h); }

  // The frames of one epoch at simulated time t (1005 first when `with_arp`).
  std::vector<std::vector<std::uint8_t>> epoch(Time t, bool with_arp);

  const Eigen::Vector3d& arp_ecef() const { return ecef_; }
  std::uint64_t frames_sent() const { return frames_; }
  std::uint64_t bytes_sent() const { return bytes_; }

 private:
  void emit(std::span<const std::uint8_t> frame);
  std::vector<std::uint8_t> msm7(int type, Time t, int nsat, bool last);

  Eigen::Vector3d ecef_;
  int station_id_;
  double arp_period_s_, obs_period_s_;
  std::mt19937_64 rng_;
  FrameHandler handler_;
  TimerHandle arp_timer_, obs_timer_;
  Executor* ex_ = nullptr;
  std::uint64_t frames_ = 0, bytes_ = 0;
};

// A TCP server on address:port (127.0.0.1 by default) that writes every frame it is given to
// every connected client (a client that cannot keep up, >1 MB queued, is dropped). Runs on the
// real-time executor's io_context; no threads.
class RtcmTcpServer {
 public:
  // @param port 0 picks a free port (see port()).
  // @param address the local address to listen on (a base on the field network: that network's
  //   own address of this host, or 0.0.0.0 for every interface).
  // @throws boost::system::system_error when the port cannot be bound.
  RtcmTcpServer(boost::asio::io_context& io, std::uint16_t port,
                boost::asio::ip::address address = boost::asio::ip::address_v4::loopback());
  ~RtcmTcpServer();
  std::uint16_t port() const { return port_; }
  void send(std::span<const std::uint8_t> frame);
  std::size_t clients() const { return clients_.size(); }

 private:
  struct Client;
  void accept();

  boost::asio::ip::tcp::acceptor acceptor_;
  std::uint16_t port_;
  std::list<std::shared_ptr<Client>> clients_;
  std::shared_ptr<bool> alive_;
};

}  // namespace aerie::sim
