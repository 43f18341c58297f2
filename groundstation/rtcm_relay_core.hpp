// The part of the RTK correction relay that runs on any executor (see rtcm_relay.hpp for the
// relay as a whole): framing, relay_seq, the two-link fan-out and the health counters, fed with
// the source's bytes; the health as a message and its 1 Hz publisher. Used alone in lockstep
// runs, where the simulated base's bytes are fed in and the second link is a function.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/bus.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/rtcm3.hpp"

namespace aerie {

AERIE_ENUM(RtcmSourceState, std::uint8_t, kConnecting, kConnected, kWaitingToReconnect, kFinished);

// Health of the input side, for the ground-station view.
struct RtcmSourceHealth {
  std::string url;
  RtcmSourceState state = RtcmSourceState::kConnecting;
  std::string last_error;                  // why the source was last closed; empty if never
  double bytes_per_s = 0;                  // [bytes/s] over the rate window
  double frames_per_s = 0;                 // [1/s] valid frames, over the rate window
  std::optional<Duration> last_frame_age;  // since the last valid frame; unset before the first
  std::uint64_t bytes = 0;                 // [bytes] received in total
  std::uint64_t frames = 0;                // valid frames in total
  std::uint64_t crc_errors = 0;            // candidate frames refused by CRC-24Q
  std::uint64_t skipped_bytes = 0;         // [bytes] outside valid frames (garbage, cut frames)
  std::uint64_t reconnects = 0;  // times the source was opened again after the first (attempts)
};

// Health of one output link.
struct RtcmLinkHealth {
  bool enabled = true;
  double bytes_per_s = 0;   // [bytes/s] of RTCM frames sent, over the rate window
  double frames_per_s = 0;  // [1/s]
  std::optional<Duration> last_frame_age;
  std::uint64_t bytes = 0;  // [bytes] of RTCM frames sent (not counting the rtcm_t envelope)
  std::uint64_t frames = 0;
  std::uint64_t send_failures = 0;  // frames the transport refused
};

struct RtcmRelayHealth {
  RtcmSourceHealth source;
  RtcmLinkHealth lcm;
  RtcmLinkHealth udp;
  std::int64_t last_relay_seq = 0;
};

// The second link's transport: sends one datagram (the LCM encoding of an rtcm_t with link =
// LINK_UDP_BROADCAST) and returns false when the transport refused it (counted as a send
// failure). Called from within RtcmRelayCore::feed()/finish(); the view is valid during the call
// only; it must not call back into the core.
using RtcmDatagramSink = std::function<bool(std::span<const std::uint8_t> datagram)>;

// Sees every valid frame once, after its LCM publish and before the second link; the view is valid
// during the call only; it must not call back into the core.
using RtcmFrameObserver = std::function<void(std::span<const std::uint8_t> frame)>;

struct RtcmRelayCoreOptions {
  std::string source_name = "feed";                // the source as shown in health().source.url
  Duration rate_window = std::chrono::seconds(5);  // rates are averaged over this long
  RtcmFrameObserver on_frame;                      // e.g. an NTRIP caster; empty: none
};

// Framing, sequencing, two-link fan-out and health counters of the relay, on any Executor.
//
// Contract:
//   - feed(bytes) takes the next bytes of the source's stream, in order, in chunks of any size;
//     every valid frame (rtcm3::Framer: preamble, 10-bit length, CRC-24Q) is sent at once, before
//     feed() returns: first on the bus (rtcm_t, channels::kRtcm, link LINK_LCM), then to the sink
//     (same header, same relay_seq, link LINK_UDP_BROADCAST), each signed by `signer` (the
//     ground station; header.sender is its node id). relay_seq is 1, 2, 3... per core.
//     header.utime is the executor's now() at the frame: in lockstep the simulated time.
//   - Bad candidates (CRC) and bytes outside frames are counted and dropped; the framer
//     resynchronises byte by byte.
//   - Rates [bytes/s, 1/s] are differences of counters sampled every rate_window / 5 on the
//     executor (first sample at construction), so in lockstep they are in simulated time and
//     deterministic. Ages are measured on the executor's clock.
//   - No sink (an empty function): the second link is disabled (health().udp.enabled false).
//   - Nothing here blocks, sleeps or starts threads; not thread-safe (one executor thread).
class RtcmRelayCore {
 public:
  // @throws std::invalid_argument when options.rate_window is not positive.
  // `stamps`, if given, is the clock the frames are stamped with (header.utime) when it is not
  // `executor`'s: the nodes' simulated clock, for a relay whose I/O runs on the wall clock.
  // @pre bus, executor, signer and stamps outlive the core.
  RtcmRelayCore(Bus& bus, Executor& executor, const Signer& signer, RtcmRelayCoreOptions options,
                RtcmDatagramSink second_link = {}, const Executor* stamps = nullptr);
  RtcmRelayCore(const RtcmRelayCore&) = delete;
  RtcmRelayCore& operator=(const RtcmRelayCore&) = delete;

  // The next bytes of the source's stream. Returns the number of valid frames sent.
  std::size_t feed(std::span<const std::uint8_t> bytes);
  // End of the stream: frames what is pending without waiting for more (the rest counts as
  // skipped); the source state becomes kFinished. Returns the number of frames sent.
  std::size_t finish();
  // The source was cut (reconnect): what is pending of a cut frame is dropped (skipped).
  void discard_pending();

  // Counters of the input and both links. source.url is options.source_name, source.state
  // kConnected (kFinished after finish()); RtcmRelay fills in its source's own url, state,
  // last error and reconnects.
  RtcmRelayHealth health() const;

  std::uint64_t frames() const { return source_.frames; }
  std::int64_t last_relay_seq() const { return relay_seq_; }

 private:
  struct Counters {
    std::uint64_t bytes = 0;
    std::uint64_t frames = 0;
  };
  struct Sample {
    Time t;
    Counters source, lcm, udp;
  };
  void on_frame(std::span<const std::uint8_t> frame);
  void sample();

  Executor& executor_;
  const Signer& signer_;
  RtcmRelayCoreOptions options_;
  RtcmDatagramSink sink_;
  Publisher<aerie_msgs::rtcm_t> publisher_;
  rtcm3::Framer framer_;
  rtcm3::Framer::FrameHandler frame_handler_;
  aerie_msgs::rtcm_t msg_{};
  std::vector<std::uint8_t> datagram_;
  bool finished_ = false;
  std::optional<Time> last_frame_, last_lcm_, last_udp_;
  Counters source_, lcm_, udp_;
  std::uint64_t lcm_failures_ = 0, udp_failures_ = 0;
  std::int64_t relay_seq_ = 0;
  std::deque<Sample> samples_;
  TimerHandle sample_timer_;
};

// The relay's health as a bus message (ages and rates in seconds; unset ages as -1).
aerie_msgs::rtcm_relay_health_t to_message(const RtcmRelayHealth& health);
// The inverse of to_message() (negative ages unset; an unknown source state is kConnecting): the
// health as a listener on the bus receives it, its ages as they were when it was published.
RtcmRelayHealth from_message(const aerie_msgs::rtcm_relay_health_t& message);

// Publishes the health that `health` returns as rtcm_relay_health_t on channels::kRtcmHealth
// every `period` (first at one period after construction), on the executor.
class RtcmHealthPublisher {
 public:
  using HealthFn = std::function<RtcmRelayHealth()>;
  // @throws std::invalid_argument when period is not positive or health is empty.
  // @pre bus and executor outlive the publisher; health stays callable as long.
  RtcmHealthPublisher(Bus& bus, Executor& executor, HealthFn health,
                      Duration period = std::chrono::seconds(1),
                      std::int32_t sender = aerie_msgs::header_t::GROUND_STATION);

  std::uint64_t published() const { return published_; }

 private:
  HealthFn health_;
  Publisher<aerie_msgs::rtcm_relay_health_t> publisher_;
  std::uint64_t published_ = 0;
  TimerHandle timer_;
};

}  // namespace aerie
