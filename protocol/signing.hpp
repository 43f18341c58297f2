// Authentication of control messages (commands, missions, drop-box semaphore), in the spirit of
// MAVLink 2 message signing: HMAC-SHA256 with a pre-shared key over the whole encoded message,
// whose header carries the sender's timestamp and sequence number for replay protection.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "protocol/codec.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/time.hpp"

namespace aerie {

// A pre-shared key. id 0 is reserved for "unsigned".
struct SigningKey {
  std::int32_t id = 0;
  std::vector<std::uint8_t> secret;  // at least kMinKeyBytes
};

inline constexpr std::size_t kMinKeyBytes = 32;

// Reads a key file: one key per line, "ID HEX" (ID a positive integer, HEX the secret, at least
// 64 hex digits); blank lines and lines starting with '#' are ignored.
// @throws std::runtime_error "FILE:LINE: what is wrong" for a missing file, a malformed line, a
//         short key, a duplicate id, or a file with no key; the file's bytes are never echoed.
std::vector<SigningKey> load_keys(const std::filesystem::path& file);

// A new random key (OpenSSL's CSPRNG). @throws std::runtime_error when the RNG fails.
SigningKey generate_key(std::int32_t id);

// Writes keys to `file` readable by the owner only, atomically (a temporary file renamed over).
// @throws std::runtime_error when the file cannot be written.
void write_keys(const std::filesystem::path& file, const std::vector<SigningKey>& keys);

// A message type that carries a header and a signature.
template <class T>
concept SignedMessage = LcmMessage<T> && requires(T m) {
  { m.header.utime } -> std::convertible_to<std::int64_t>;
  { m.header.seq } -> std::convertible_to<std::int64_t>;
  { m.header.sender } -> std::convertible_to<std::int32_t>;
  m.signature.key_id;
  m.signature.hmac[0];
};

using Mac = std::array<std::uint8_t, 32>;

// HMAC-SHA256 of `data` under `key`.
Mac hmac_sha256(const SigningKey& key, std::span<const std::uint8_t> data);

class Signer {
 public:
  // @throws std::invalid_argument for key id 0 or a secret shorter than kMinKeyBytes.
  explicit Signer(SigningKey key);

  // Fills msg.signature; sign after the header is final (utime, sender, seq are signed).
  template <SignedMessage T>
  void sign(T& msg) const {
    msg.signature.key_id = key_.id;
    std::memset(msg.signature.hmac, 0, sizeof msg.signature.hmac);
    const Mac mac = hmac_sha256(key_, encode(msg));
    std::memcpy(msg.signature.hmac, mac.data(), mac.size());
  }

  std::int32_t key_id() const { return key_.id; }

 private:
  SigningKey key_;
};

// name_of: "ACCEPTED", "UNSIGNED", "UNKNOWN_KEY", "BAD_MAC", "STALE", "REPLAYED".
AERIE_ENUM(Verdict, std::uint8_t, kAccepted, kUnsigned, kUnknownKey, kBadMac, kStale, kReplayed);

struct Verification {
  Verdict verdict;
  std::string reason;  // empty when accepted; otherwise says why, for the log
  bool ok() const { return verdict == Verdict::kAccepted; }
};

// Checks signatures and rejects replays. A message is accepted when its key is known, its MAC
// matches, its utime is within `window` of the receiver's clock, and its (utime, seq) is greater
// than that of the last message accepted from the same sender, type and channel.
class Verifier {
 public:
  // @throws std::invalid_argument for a key with id 0, a short secret, or a duplicate id.
  explicit Verifier(std::vector<SigningKey> keys, Duration window = std::chrono::seconds(30));

  template <SignedMessage T>
  Verification verify(const T& msg, std::string_view channel, Time now) {
    if (msg.signature.key_id == 0) return reject(Verdict::kUnsigned, "unsigned", msg, channel);
    auto key = keys_.find(msg.signature.key_id);
    if (key == keys_.end()) {
      return reject(Verdict::kUnknownKey, "unknown key id " + std::to_string(msg.signature.key_id),
                    msg, channel);
    }
    T copy = msg;
    std::memset(copy.signature.hmac, 0, sizeof copy.signature.hmac);
    Mac given;
    std::memcpy(given.data(), msg.signature.hmac, given.size());
    if (!mac_equal(hmac_sha256(key->second, encode(copy)), given)) {
      return reject(Verdict::kBadMac, "signature does not match (tampered or wrong key)", msg,
                    channel);
    }
    return check_fresh(T::getHash(), msg.header.sender, msg.header.utime, msg.header.seq, channel,
                       now, T::getTypeName());
  }

  // Whether a key with this id is known.
  bool has_key(std::int32_t key_id) const { return keys_.count(key_id) > 0; }

 private:
  template <class T>
  Verification reject(Verdict v, std::string why, const T& msg, std::string_view channel) {
    return Verification{v, std::string(T::getTypeName()) + " from " +
                               std::to_string(msg.header.sender) + " on " + std::string(channel) +
                               ": " + why};
  }
  static bool mac_equal(const Mac& a, const Mac& b);
  Verification check_fresh(std::int64_t type_hash, std::int32_t sender, std::int64_t utime,
                           std::int64_t seq, std::string_view channel, Time now,
                           const char* type_name);

  std::map<std::int32_t, SigningKey> keys_;
  Duration window_;
  std::map<std::tuple<std::int32_t, std::int64_t, std::string>,
           std::pair<std::int64_t, std::int64_t>>
      last_;
};

}  // namespace aerie
