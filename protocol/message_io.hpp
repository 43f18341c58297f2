// Typed publishing and subscribing on a Bus: headers stamped, control messages signed, bytes
// decoded, their content checked (message_checks.hpp) and signatures verified before a node sees
// them.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "protocol/bus.hpp"
#include "protocol/codec.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/signing.hpp"

namespace aerie {

template <class T>
concept HasHeader = requires(T m) {
  m.header.utime;
};

// Publishes messages of one type on one channel for one sender. Stamps header.utime from the
// executor's clock and header.sender; signs the message when constructed with a Signer (and the
// type has a signature), header.seq then counting the signer's messages of this type (1, 2, ...,
// across channels); unsigned, header.seq counts this publisher's messages from 1.
// @pre bus, executor and signer outlive the publisher.
// @throws std::invalid_argument when the signer signs for another node than `sender`.
template <LcmMessage T>
requires HasHeader<T>
class Publisher {
 public:
  Publisher(Bus& bus, const Executor& executor, std::string channel, std::int32_t sender,
            const Signer* signer = nullptr)
      : bus_(&bus),
        executor_(&executor),
        channel_(std::move(channel)),
        sender_(sender),
        signer_(signer) {
    if (signer_ != nullptr && signer_->node_id() != sender_)
      throw std::invalid_argument("publisher on " + channel_ + " for sender " +
                                  std::to_string(sender_) + " with the signer of node " +
                                  std::to_string(signer_->node_id()));
  }

  // Stamps and (if set up) signs `msg` in place, then publishes it. Returns what Bus::publish
  // returns.
  bool publish(T& msg) { return publish_at(msg, executor_->now()); }

  // As publish(), stamped `at` instead of the executor's time (a client that signs with the
  // clock of the node it talks to).
  bool publish_at(T& msg, Time at) {
    msg.header.utime = to_utime(at);
    msg.header.sender = sender_;
    if constexpr (SignedMessage<T>) {
      if (signer_ != nullptr) {
        msg.header.seq = seq_ = signer_->template next_seq<T>();
        signer_->sign(msg);
        return bus_->publish(channel_, encode(msg));
      }
    }
    msg.header.seq = ++seq_;
    return bus_->publish(channel_, encode(msg));
  }

  const std::string& channel() const { return channel_; }
  std::int64_t last_seq() const { return seq_; }

 private:
  Bus* bus_;
  const Executor* executor_;
  std::string channel_;
  std::int32_t sender_;
  const Signer* signer_;
  std::int64_t seq_ = 0;
};

// Counts what a typed subscription refused, so nothing is dropped unseen.
struct DropCounter {
  std::uint64_t undecodable = 0;
  std::uint64_t invalid = 0;  // decoded, but refused by check_message()
  std::uint64_t unauthenticated = 0;
};

// Warns about dropped messages of one subscription, at most once per `kInterval` of the wall clock
// (an attacker's flood must not flood the log), saying how many were dropped in between.
class DropWarnings {
 public:
  static constexpr std::chrono::seconds kInterval{1};

  void warn(std::string_view channel, std::string_view what, const std::string& reason) {
    const auto now = std::chrono::steady_clock::now();
    if (logged_ && now - last_ < kInterval) {
      ++suppressed_;
      return;
    }
    if (suppressed_ > 0) {
      spdlog::warn(
          "dropped {} on {}: {} ({} more dropped on this subscription since the last "
          "warning)",
          what, channel, reason, suppressed_);
    } else {
      spdlog::warn("dropped {} on {}: {}", what, channel, reason);
    }
    logged_ = true;
    last_ = now;
    suppressed_ = 0;
  }

 private:
  bool logged_ = false;
  std::chrono::steady_clock::time_point last_{};
  std::uint64_t suppressed_ = 0;
};

// Subscribes `handler(const T&, std::string_view channel)` to `pattern`. Bytes that do not decode
// as T, and messages whose content check_message() refuses (a NaN, an id or a count out of range:
// message_checks.hpp), never reach the handler: they are counted in `drops` if given and logged
// with the channel and the reason (rate-limited, DropWarnings).
// @pre drops, if given, outlives the subscription.
template <LcmMessage T, class Fn>
[[nodiscard]] Subscription subscribe(Bus& bus, std::string pattern, Fn handler,
                                     DropCounter* drops = nullptr) {
  return bus.subscribe(
      std::move(pattern), [handler = std::move(handler), drops,
                           warnings = DropWarnings()](const BusMessage& m) mutable {
        auto msg = decode<T>(m.data);
        if (!msg) {
          if (drops != nullptr) ++drops->undecodable;
          warnings.warn(m.channel, "a message", msg.error().message);
          return;
        }
        if (std::string problem = check_message(*msg); !problem.empty()) {
          if (drops != nullptr) ++drops->invalid;
          warnings.warn(m.channel, std::string("an invalid ") + T::getTypeName(), problem);
          return;
        }
        handler(*msg, m.channel);
      });
}

// As subscribe(), but only messages that `verifier` accepts reach the handler; the others are
// counted as unauthenticated and logged with the verifier's reason (rate-limited, DropWarnings).
// @pre verifier and executor (and drops, if given) outlive the subscription.
template <SignedMessage T, class Fn>
[[nodiscard]] Subscription subscribe_signed(Bus& bus, std::string pattern, Verifier& verifier,
                                            const Executor& executor, Fn handler,
                                            DropCounter* drops = nullptr) {
  return subscribe<T>(
      bus, std::move(pattern),
      [handler = std::move(handler), &verifier, &executor, drops, warnings = DropWarnings()](
          const T& msg, std::string_view channel) mutable {
        const Verification v = verifier.verify(msg, channel, std::optional<Time>(executor.now()));
        if (!v.ok()) {
          if (drops != nullptr) ++drops->unauthenticated;
          warnings.warn(channel, "an unauthenticated message", v.reason);
          return;
        }
        handler(msg, channel);
      },
      drops);
}

}  // namespace aerie
