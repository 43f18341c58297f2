// Receive side of the RTK correction relay, for agents: the relay sends every RTCM frame on two
// links (LCM and UDP broadcast) with the same relay_seq; this passes each frame once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "aerie_msgs/rtcm_t.hpp"

namespace aerie {

struct RtcmDedupStats {
  std::uint64_t passed = 0;      // frames handed on
  std::uint64_t duplicates = 0;  // copies of a frame already passed (the other link, or a repeat)
  std::uint64_t stale = 0;       // older than the reordering window: passed long ago or lost
  std::uint64_t restarts = 0;    // relay restarts detected (relay_seq began again)
  std::uint64_t invalid = 0;     // relay_seq < 1
};

// Passes each (header.sender, relay_seq) once, whichever link brings it first.
//
// Within one relay run relay_seq counts up from 1 and header.utime [us] never decreases. A frame
// up to `window` sequence numbers behind the newest one is passed if it was not seen yet (the
// links reorder), refused if it was; anything further behind is stale. A frame whose relay_seq
// is behind the newest but whose header.utime is later than the newest frame's is from a relay
// that restarted: the history of that sender is forgotten and the frame passes. (A relay whose
// wall clock steps back by more than the time since its restart is not told from a replay.)
// Memory: `window` sequence numbers per sender.
class RtcmDedup {
 public:
  static constexpr std::size_t kDefaultWindow = 1024;

  // @pre window >= 1, else std::invalid_argument.
  explicit RtcmDedup(std::size_t window = kDefaultWindow);

  // True when `msg` is the first copy of its frame: hand msg.frame to the GNSS receiver.
  bool accept(const aerie_msgs::rtcm_t& msg);

  const RtcmDedupStats& stats() const { return stats_; }

 private:
  struct Sender {
    std::int64_t newest_seq = 0;
    std::int64_t newest_utime = 0;
    std::vector<std::int64_t> seen;  // seen[seq % window] == seq when seq was passed
  };
  void restart(Sender& s);

  std::size_t window_;
  std::map<std::int32_t, Sender> senders_;
  RtcmDedupStats stats_;
};

}  // namespace aerie
