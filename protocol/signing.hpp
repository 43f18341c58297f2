// Authentication of the messages that drive decisions: every node signs what it sends with its
// own Ed25519 private key (protocol/node_key.hpp); a message's signer is its header.sender; a
// receiver checks it with that sender's public key from the roster (protocol/roster.hpp), the
// sender's right to send it from the policy table (protocol/message_policy.hpp), and its
// freshness. Nobody can speak for another node: holding one node's key gives its messages only.
//
// Signed bytes: the LCM encoding of the whole message with signature.ed25519 set to zeros; the
// header's utime, sender and seq are inside them.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "protocol/codec.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/message_policy.hpp"
#include "protocol/node_key.hpp"
#include "protocol/roster.hpp"
#include "protocol/time.hpp"

namespace aerie {

// A message type that carries a header and a signature.
template <class T>
concept SignedMessage = LcmMessage<T> && requires(T m) {
  { m.header.utime } -> std::convertible_to<std::int64_t>;
  { m.header.seq } -> std::convertible_to<std::int64_t>;
  { m.header.sender } -> std::convertible_to<std::int32_t>;
  m.signature.ed25519[0];
};

// The bytes a signature covers: `msg` encoded with its signature zeroed.
template <SignedMessage T>
std::vector<std::uint8_t> signed_bytes(const T& msg) {
  T copy = msg;
  std::memset(copy.signature.ed25519, 0, sizeof copy.signature.ed25519);
  return encode(copy);
}

// Signs as one node. Its only state is the per-type sequence counter of the node's messages.
class Signer {
 public:
  // @param node_id the header.sender of everything this signer signs.
  Signer(std::int32_t node_id, PrivateKey key) : id_(node_id), key_(std::move(key)) {}

  // Fills msg.signature; sign after the header is final (utime, sender, seq are signed).
  // @pre msg.header.sender == node_id() (else receivers refuse it).
  template <SignedMessage T>
  void sign(T& msg) const {
    const Signature s = key_.sign(signed_bytes(msg));
    std::memcpy(msg.signature.ed25519, s.data(), s.size());
  }

  // The next header.seq of this node's messages of type T: 1, 2, ... per type, whatever the
  // channel (receivers check replay per sender and type).
  template <SignedMessage T>
  std::int64_t next_seq() const {
    return ++seq_[T::getHash()];
  }

  std::int32_t node_id() const { return id_; }
  const PublicKey& public_key() const { return key_.public_key(); }

 private:
  std::int32_t id_;
  PrivateKey key_;
  mutable std::map<std::int64_t, std::int64_t> seq_;
};

// name_of: "ACCEPTED", "UNSIGNED", "UNKNOWN_SENDER", "NOT_ALLOWED", "BAD_SIGNATURE", "STALE",
// "FUTURE", "REPLAYED".
AERIE_ENUM(Verdict, std::uint8_t, kAccepted, kUnsigned, kUnknownSender, kNotAllowed, kBadSignature,
           kStale, kFuture, kReplayed);

struct Verification {
  Verdict verdict;
  std::string reason;  // empty when accepted; otherwise says why, for the log
  bool ok() const { return verdict == Verdict::kAccepted; }
};

struct VerifierOptions {
  Duration max_age = std::chrono::seconds(30);   // older than the receiver's clock by more: stale
  Duration max_ahead = std::chrono::seconds(2);  // newer than the receiver's clock by more: refused
};

// Checks, in this order (cheap checks before the signature): signed at all; the sender is in the
// roster; the policy table lets its role send this type on this channel with this content; the
// signature verifies under the sender's key; utime is at most max_age behind and max_ahead ahead
// of the receiver's clock `now` (unchecked when `now` is nullopt: a receiver that does not know
// the time yet); (utime, seq) is after the last message accepted from the same sender and type
// on any channel (unless the policy says otherwise). Replay state is kept for roster members
// only: at most one entry per node and type.
//
// One Verifier per receiving component: two components verifying the same message through one
// Verifier would see it as a replay the second time.
class Verifier {
 public:
  explicit Verifier(Roster roster, VerifierOptions options = {})
      : roster_(std::move(roster)), options_(options) {}

  template <SignedMessage T>
  Verification verify(const T& msg, std::string_view channel, std::optional<Time> now) {
    const std::string who = std::string(T::getTypeName()) + " from " +
                            std::to_string(msg.header.sender) + " on " + std::string(channel) +
                            ": ";
    Signature sig;
    std::memcpy(sig.data(), msg.signature.ed25519, sig.size());
    if (sig == Signature{}) return {Verdict::kUnsigned, who + "unsigned"};
    const RosterNode* node = roster_.find(msg.header.sender);
    if (node == nullptr) {
      return {Verdict::kUnknownSender, who + "sender is not in the fleet file's nodes"};
    }
    const MessageRule* rule = find_rule(T::getTypeName(), channel);
    if (rule == nullptr)
      return {Verdict::kNotAllowed, who + "this type is not sent on this channel"};
    if (std::string why = check_rule(*rule, channel, *node, facts_of(msg)); !why.empty())
      return {Verdict::kNotAllowed, who + why};
    if (!node->key.verify(signed_bytes(msg), sig)) {
      return {Verdict::kBadSignature,
              who + "signature does not verify with the sender's key (tampered or forged)"};
    }
    return check_fresh(who, T::getHash(), *node, msg.header.utime, msg.header.seq, now,
                       rule->replay_checked);
  }

  const Roster& roster() const { return roster_; }

 private:
  Verification check_fresh(const std::string& who, std::int64_t type_hash, const RosterNode& node,
                           std::int64_t utime, std::int64_t seq, std::optional<Time> now,
                           bool replay_checked);

  Roster roster_;
  VerifierOptions options_;
  std::map<std::pair<std::int32_t, std::int64_t>, std::pair<std::int64_t, std::int64_t>> last_;
};

}  // namespace aerie
