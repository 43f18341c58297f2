// The relay's NTRIP caster (`aerie-gs --rtcm-serve ntrip://[USER:PASSWORD@][IP]:PORT/MOUNT`):
// other tools (an autopilot's ground station, RTKLIB) take the relay's corrections from it.
//   - GET / (or any unknown mount point from an NTRIP 1 client): the sourcetable, one STR line
//     for the mount point (its position from the stream's 1005/1006 once seen), then closed.
//     An NTRIP 2 client asking for an unknown mount point gets 404.
//   - GET /MOUNT: with the right Basic credentials (when a user is set; else 401), the stream:
//     NTRIP 1 clients (no "Ntrip-Version: Ntrip/2.0" header) get "ICY 200 OK" and the raw
//     frames, NTRIP 2 clients HTTP/1.1 200 gnss/data with one chunk per frame. Whatever the
//     client sends afterwards (GGA) is read and ignored.
//   - send(frame) queues the frame for every streaming client and returns at once; a client
//     with more than max_queued_bytes not yet taken by its socket is dropped (slow or gone), so
//     no client ever slows the relay.
// Everything on the executor's io_context, no threads, no blocking calls.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <cstdint>
#include <list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "groundstation/rtcm_transport.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/realtime_executor.hpp"

namespace aerie {

struct NtripCasterOptions {
  std::string address = "0.0.0.0";  // numeric IP to listen on
  std::uint16_t port = 2101;        // 0: any free port (see NtripCaster::port())
  std::string mount = "AERIE";
  std::string user, password;                // clients must authenticate when user is set
  std::size_t max_queued_bytes = 64 * 1024;  // [bytes] a client further behind is dropped

  // ntrip://[USER[:PASSWORD]@][IP]:PORT/MOUNT (IP empty: every address).
  // @throws std::invalid_argument naming the URL and what is wrong with it.
  static NtripCasterOptions parse(std::string_view url);
  // The URL clients use (without the password), for logs.
  std::string url() const;
};

struct NtripCasterStats {
  std::uint64_t connections = 0;   // accepted TCP connections
  std::uint64_t sourcetables = 0;  // sourcetables answered
  std::uint64_t streams = 0;       // clients that were given the stream
  std::uint64_t refused = 0;       // 400, 401, 404 answers
  std::uint64_t dropped_slow = 0;  // streaming clients dropped for falling behind
  std::uint64_t frames = 0;        // frames given to send()
};

class NtripCaster {
 public:
  // Listens at once. @throws std::invalid_argument for a non-numeric address or an empty mount
  // point; std::runtime_error naming the address when it cannot listen there.
  // @pre executor outlives the caster.
  NtripCaster(RealtimeExecutor& executor, NtripCasterOptions options);
  ~NtripCaster();
  NtripCaster(const NtripCaster&) = delete;
  NtripCaster& operator=(const NtripCaster&) = delete;

  // Queues one RTCM frame for every streaming client.
  void send(std::span<const std::uint8_t> frame);

  std::uint16_t port() const { return port_; }
  std::size_t streaming_clients() const;
  const NtripCasterStats& stats() const { return stats_; }
  const NtripCasterOptions& options() const { return options_; }

 private:
  struct Session;
  void accept();
  void read(const std::shared_ptr<Session>& s);
  void on_request(const std::shared_ptr<Session>& s);
  void write(const std::shared_ptr<Session>& s);
  void answer_and_close(const std::shared_ptr<Session>& s, std::string answer);
  void drop(const std::shared_ptr<Session>& s);
  std::string sourcetable() const;

  RealtimeExecutor& executor_;
  NtripCasterOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::uint16_t port_ = 0;
  std::list<std::shared_ptr<Session>> sessions_;
  std::optional<Geodetic> base_;
  NtripCasterStats stats_;
  RtcmCompletionGuard guard_;
};

}  // namespace aerie
