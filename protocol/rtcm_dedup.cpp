#include "protocol/rtcm_dedup.hpp"

#include <stdexcept>

namespace aerie {

RtcmDedup::RtcmDedup(std::size_t window) : window_(window) {
  if (window_ == 0) throw std::invalid_argument("RtcmDedup: the window must hold at least 1");
}

void RtcmDedup::restart(Sender& s) {
  s.newest_seq = 0;
  s.newest_utime = 0;
  s.seen.assign(window_, 0);
}

bool RtcmDedup::accept(const aerie_msgs::rtcm_t& msg) {
  const std::int64_t seq = msg.relay_seq;
  const std::int64_t utime = msg.header.utime;
  if (seq < 1) {
    ++stats_.invalid;
    return false;
  }
  auto [it, fresh] = senders_.try_emplace(msg.header.sender);
  Sender& s = it->second;
  if (fresh) restart(s);
  const auto slot = [&](std::int64_t q) -> std::int64_t& {
    return s.seen[static_cast<std::size_t>(q % static_cast<std::int64_t>(window_))];
  };

  if (seq <= s.newest_seq) {
    if (utime > s.newest_utime) {
      ++stats_.restarts;
      restart(s);
    } else if (s.newest_seq - seq >= static_cast<std::int64_t>(window_)) {
      ++stats_.stale;
      return false;
    } else if (slot(seq) == seq) {
      ++stats_.duplicates;
      return false;
    } else {
      slot(seq) = seq;  // late, not seen yet: reordered between the links
      ++stats_.passed;
      return true;
    }
  }
  // Newest so far. (Slots of sequence numbers skipped over keep older values, which can never
  // equal a number inside the window, so they read as not seen.)
  slot(seq) = seq;
  s.newest_seq = seq;
  if (utime > s.newest_utime) s.newest_utime = utime;
  ++stats_.passed;
  return true;
}

}  // namespace aerie
