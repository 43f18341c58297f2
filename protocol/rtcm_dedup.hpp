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
  std::uint64_t resyncs = 0;     // a sender's history dropped for a steady stream behind it
  std::uint64_t invalid = 0;     // relay_seq < 1
  std::uint64_t evicted = 0;     // senders forgotten to make room for a new one
};

// Passes each (header.sender, relay_seq) once, whichever link brings it first.
//
// Within one relay run relay_seq counts up from 1 and header.utime [us] never decreases. A frame
// up to `window` sequence numbers behind the newest one is passed if it was not seen yet (the
// links reorder), refused if it was; anything further behind is stale. A frame whose relay_seq
// is behind the newest but whose header.utime is later than the newest frame's is from a relay
// that restarted: the history of that sender is forgotten and the frame passes. (A relay whose
// wall clock steps back by more than the time since its restart is not told from a replay.)
//
// One bad frame cannot silence a sender: after a frame with a huge relay_seq (or a utime far in
// the future), the genuine stream arrives stale; kResyncAfter stale frames in a row with rising
// relay_seq make the dedup drop that sender's history and follow the stream again (the frames
// refused until then are lost, at most kResyncAfter - 1).
//
// Memory is bounded: `window` sequence numbers for each of at most `max_senders` senders. A frame
// from a new sender when that many are tracked first forgets the sender heard least recently
// (counted in `evicted`), so a flood of sender ids costs nothing beyond that bound.
class RtcmDedup {
 public:
  static constexpr std::size_t kDefaultWindow = 1024;
  static constexpr std::size_t kDefaultMaxSenders = 8;
  static constexpr int kResyncAfter = 8;

  // @pre window >= 1 and max_senders >= 1, else std::invalid_argument.
  explicit RtcmDedup(std::size_t window = kDefaultWindow,
                     std::size_t max_senders = kDefaultMaxSenders);

  // True when `msg` is the first copy of its frame: hand msg.frame to the GNSS receiver.
  bool accept(const aerie_msgs::rtcm_t& msg);

  const RtcmDedupStats& stats() const { return stats_; }
  // Senders whose history is kept now (at most max_senders).
  std::size_t senders() const { return senders_.size(); }

 private:
  struct Sender {
    std::int64_t newest_seq = 0;
    std::int64_t newest_utime = 0;
    std::vector<std::int64_t> seen;  // seen[seq % window] == seq when seq was passed
    std::uint64_t heard = 0;         // accept() call that last brought a frame of this sender
    std::int64_t behind_seq = 0;     // newest relay_seq of the current run of stale frames
    int behind_run = 0;              // stale frames in that run, each later than the one before
  };
  void restart(Sender& s);
  Sender& sender(std::int32_t id);

  std::size_t window_;
  std::size_t max_senders_;
  std::map<std::int32_t, Sender> senders_;
  std::uint64_t calls_ = 0;
  RtcmDedupStats stats_;
};

}  // namespace aerie
