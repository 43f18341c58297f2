// One way of reading an RTCM source's bytes (tcp, udp, serial, file, ntrip), as the relay sees it:
// open, bytes as they come, and the end (an error, the other end closing, or the end of a file).
// The relay (RtcmRelay) owns the reconnection, the stall watchdog and the framing; a transport only
// moves bytes. Every transport runs on the RealtimeExecutor's io_context: no threads, no
// blocking calls.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "groundstation/rtcm_source.hpp"
#include "protocol/executor.hpp"
#include "protocol/realtime_executor.hpp"

namespace aerie {

// What a transport reports, always on the executor's thread. Each may be called from within
// open() (a source set up synchronously, or failing to be), never after close().
struct RtcmTransportHandlers {
  std::function<void()> connected;  // open: bytes may come
  // The next bytes; the view is valid during the call only. May close() the transport.
  std::function<void(std::span<const std::uint8_t>)> bytes;
  std::function<void(const std::string& reason)> failed;  // closed by an error or the other end
  std::function<void()> finished;                         // the end of a file that does not loop
};

class RtcmTransport {
 public:
  virtual ~RtcmTransport() = default;

  // Opens the source and starts reading, reporting through `handlers`. Failure is reported as
  // handlers.failed (then the transport is closed), never thrown. @pre closed.
  virtual void open(RtcmTransportHandlers handlers) = 0;
  // Closes the source; no handler is called after this. Closing a closed transport is a no-op.
  virtual void close() = 0;
  // False for a source whose silence means nothing (a throttled file).
  virtual bool can_stall() const { return true; }
  // The local port of a listening source once connected (udp:// given as port 0); 0 otherwise.
  virtual std::uint16_t local_port() const { return 0; }
};

// The transport of `source`. `file_tick`: a throttled file is read once per tick.
// @throws std::invalid_argument when the source's address is not a numeric IP address;
//         std::runtime_error naming the path when a serial device or file is not readable.
// @pre executor outlives the transport.
std::unique_ptr<RtcmTransport> make_rtcm_transport(RealtimeExecutor& executor,
                                                   const RtcmSource& source, Duration file_tick);

// Drops the completions of asynchronous operations started before the last close() (or after
// the owner is gone): wrap(h) calls h only while the generation it was started in is current.
class RtcmCompletionGuard {
 public:
  RtcmCompletionGuard() = default;
  RtcmCompletionGuard(const RtcmCompletionGuard&) = delete;
  RtcmCompletionGuard& operator=(const RtcmCompletionGuard&) = delete;
  ~RtcmCompletionGuard() { *alive_ = false; }

  // Invalidates every wrapped handler made so far.
  void next() { ++generation_; }

  template <class Handler>
  auto wrap(Handler h) {
    return [this, alive = std::weak_ptr<bool>(alive_), gen = generation_,
            h = std::move(h)](auto&&... args) mutable {
      const auto a = alive.lock();
      if (!a || !*a || gen != generation_) return;
      h(std::forward<decltype(args)>(args)...);
    };
  }

 private:
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
  std::uint64_t generation_ = 0;
};

}  // namespace aerie
