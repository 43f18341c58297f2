#include "protocol/signing.hpp"

#include <fmt/format.h>

namespace aerie {

Verification Verifier::check_fresh(const std::string& who, std::int64_t type_hash,
                                   const RosterNode& node, std::int64_t utime, std::int64_t seq,
                                   std::optional<Time> now, bool replay_checked) {
  if (now) {
    const Duration ahead = from_utime(utime) - *now;
    if (ahead > options_.max_ahead) {
      return {Verdict::kFuture,
              who + fmt::format("timestamp is {:.3f} s ahead of the receiver's "
                                "clock (at most {:.3f} s)",
                                to_seconds(ahead), to_seconds(options_.max_ahead))};
    }
    if (-ahead > options_.max_age) {
      return {Verdict::kStale, who + fmt::format("timestamp is {:.3f} s behind the receiver's "
                                                 "clock (at most {:.3f} s)",
                                                 to_seconds(-ahead), to_seconds(options_.max_age))};
    }
  }
  if (!replay_checked) return {Verdict::kAccepted, ""};
  const auto key = std::make_pair(node.id, type_hash);
  const auto stamp = std::make_pair(utime, seq);
  auto it = last_.find(key);
  if (it != last_.end() && stamp <= it->second) {
    return {Verdict::kReplayed,
            who + fmt::format("replayed or out of order (utime {}, seq {} not after utime {}, "
                              "seq {})",
                              utime, seq, it->second.first, it->second.second)};
  }
  last_[key] = stamp;
  return {Verdict::kAccepted, ""};
}

}  // namespace aerie
