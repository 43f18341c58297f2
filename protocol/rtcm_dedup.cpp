#include "protocol/rtcm_dedup.hpp"

#include <stdexcept>

namespace aerie {

RtcmDedup::RtcmDedup(std::size_t window, std::size_t max_senders)
    : window_(window), max_senders_(max_senders) {
  if (window_ == 0) throw std::invalid_argument("RtcmDedup: the window must hold at least 1");
  if (max_senders_ == 0) throw std::invalid_argument("RtcmDedup: max_senders must be at least 1");
}

void RtcmDedup::restart(Sender& s) {
  s.newest_seq = 0;
  s.newest_utime = 0;
  s.seen.assign(window_, 0);
  s.behind_seq = 0;
  s.behind_run = 0;
}

RtcmDedup::Sender& RtcmDedup::sender(std::int32_t id) {
  auto it = senders_.find(id);
  if (it == senders_.end()) {
    if (senders_.size() >= max_senders_) {
      auto oldest = senders_.begin();
      for (auto i = senders_.begin(); i != senders_.end(); ++i) {
        if (i->second.heard < oldest->second.heard) oldest = i;
      }
      senders_.erase(oldest);
      ++stats_.evicted;
    }
    it = senders_.try_emplace(id).first;
    restart(it->second);
  }
  it->second.heard = calls_;
  return it->second;
}

bool RtcmDedup::accept(const aerie_msgs::rtcm_t& msg) {
  ++calls_;
  const std::int64_t seq = msg.relay_seq;
  const std::int64_t utime = msg.header.utime;
  if (seq < 1) {
    ++stats_.invalid;
    return false;
  }
  Sender& s = sender(msg.header.sender);
  const auto slot = [&](std::int64_t q) -> std::int64_t& {
    return s.seen[static_cast<std::size_t>(q % static_cast<std::int64_t>(window_))];
  };

  if (seq <= s.newest_seq) {
    if (utime > s.newest_utime) {
      ++stats_.restarts;
      restart(s);
    } else if (s.newest_seq - seq >= static_cast<std::int64_t>(window_)) {
      // A stream far behind: either late copies, or the genuine stream after a bogus frame
      // jumped ahead of it. A steady run of rising sequence numbers is the latter.
      if (s.behind_run > 0 && seq > s.behind_seq) {
        ++s.behind_run;
      } else if (s.behind_run == 0 || seq < s.behind_seq) {
        s.behind_run = 1;
      }
      s.behind_seq = seq;
      if (s.behind_run < kResyncAfter) {
        ++stats_.stale;
        return false;
      }
      ++stats_.resyncs;
      restart(s);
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
  s.behind_run = 0;
  ++stats_.passed;
  return true;
}

}  // namespace aerie
