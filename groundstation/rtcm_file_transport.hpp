// file://PATH?rate=BYTES_PER_S&loop=1: a recorded RTCM stream replayed from a regular file, read
// in small pieces from executor timers (never a blocking read of the whole file): at `rate`
// [bytes/s] one read per `tick` (the fraction of a byte carried over, so the long-run rate is
// exact), or unthrottled one buffer per posted reaction. At the end it starts again (loop) or
// reports finished(). A file cannot stall (can_stall() is false).
#pragma once

#include <array>

#include "groundstation/rtcm_transport.hpp"

namespace aerie {

class RtcmFileTransport : public RtcmTransport {
 public:
  // @throws std::runtime_error naming the file when it is not readable.
  // @pre tick > 0 when source.rate_bytes_per_s > 0.
  RtcmFileTransport(RealtimeExecutor& executor, const RtcmSource& source, Duration tick);
  ~RtcmFileTransport() override { close(); }

  void open(RtcmTransportHandlers handlers) override;
  void close() override;
  bool can_stall() const override { return false; }

 private:
  void tick();
  void fail(const std::string& reason);

  Executor& executor_;
  std::string path_;
  double rate_bytes_per_s_;
  bool loop_;
  Duration tick_;
  int fd_ = -1;
  double carry_ = 0;  // [bytes] of the rate not read yet (fraction of a byte)
  RtcmTransportHandlers handlers_;
  std::array<std::uint8_t, 65536> buffer_{};
  TimerHandle timer_;
  RtcmCompletionGuard guard_;
};

}  // namespace aerie
