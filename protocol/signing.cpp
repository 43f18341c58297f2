#include "protocol/signing.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "protocol/atomic_file.hpp"

namespace aerie {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void check_key(const SigningKey& key) {
  if (key.id <= 0) throw std::invalid_argument("signing key id must be positive");
  if (key.secret.size() < kMinKeyBytes) {
    throw std::invalid_argument("signing key " + std::to_string(key.id) + " is " +
                                std::to_string(key.secret.size()) + " bytes; at least " +
                                std::to_string(kMinKeyBytes) + " are needed");
  }
}

}  // namespace

std::vector<SigningKey> load_keys(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open key file");
  std::vector<SigningKey> keys;
  std::set<std::int32_t> ids;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = file.string() + ":" + std::to_string(lineno) + ": ";
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    long long id = 0;
    std::string hex, extra;
    if (!(fields >> id >> hex) || (fields >> extra)) {
      throw std::runtime_error(where + "expected 'ID HEX' (a key id and the key in hex)");
    }
    if (id <= 0 || id > INT32_MAX) throw std::runtime_error(where + "key id must be 1..2^31-1");
    if (hex.size() % 2 != 0) throw std::runtime_error(where + "odd number of hex digits");
    SigningKey key{static_cast<std::int32_t>(id), {}};
    for (std::size_t i = 0; i < hex.size(); i += 2) {
      const int hi = hex_value(hex[i]), lo = hex_value(hex[i + 1]);
      if (hi < 0 || lo < 0) {
        throw std::runtime_error(where + "not a hex digit at column " +
                                 std::to_string(line.find(hex) + i + 1));
      }
      key.secret.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
    }
    if (key.secret.size() < kMinKeyBytes) {
      throw std::runtime_error(where + "key is " + std::to_string(key.secret.size()) +
                               " bytes; at least " + std::to_string(kMinKeyBytes) + " are needed");
    }
    if (!ids.insert(key.id).second) {
      throw std::runtime_error(where + "key id " + std::to_string(id) + " appears twice");
    }
    keys.push_back(std::move(key));
  }
  if (keys.empty()) throw std::runtime_error(file.string() + ": no key in the file");
  return keys;
}

SigningKey generate_key(std::int32_t id) {
  SigningKey key{id, std::vector<std::uint8_t>(kMinKeyBytes)};
  if (RAND_bytes(key.secret.data(), static_cast<int>(key.secret.size())) != 1) {
    throw std::runtime_error("OpenSSL's random generator failed");
  }
  check_key(key);
  return key;
}

void write_keys(const std::filesystem::path& file, const std::vector<SigningKey>& keys) {
  std::string text = "# Aerie signing keys: ID HEX. Keep this file secret.\n";
  static const char* digits = "0123456789abcdef";
  for (const auto& key : keys) {
    check_key(key);
    text += std::to_string(key.id) + ' ';
    for (std::uint8_t b : key.secret) {
      text += digits[b >> 4];
      text += digits[b & 15];
    }
    text += '\n';
  }
  write_file_atomically(file, text, 0600);
}

Mac hmac_sha256(const SigningKey& key, std::span<const std::uint8_t> data) {
  Mac mac{};
  unsigned int len = 0;
  if (HMAC(EVP_sha256(), key.secret.data(), static_cast<int>(key.secret.size()), data.data(),
           data.size(), mac.data(), &len) == nullptr ||
      len != mac.size()) {
    throw std::runtime_error("HMAC-SHA256 failed");
  }
  return mac;
}

Signer::Signer(SigningKey key) : key_(std::move(key)) { check_key(key_); }

Verifier::Verifier(std::vector<SigningKey> keys, Duration window) : window_(window) {
  for (auto& key : keys) {
    check_key(key);
    const std::int32_t id = key.id;
    if (!keys_.emplace(id, std::move(key)).second) {
      throw std::invalid_argument("signing key id " + std::to_string(id) + " given twice");
    }
  }
}

bool Verifier::mac_equal(const Mac& a, const Mac& b) {
  return CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

Verification Verifier::check_fresh(std::int64_t type_hash, std::int32_t sender, std::int64_t utime,
                                   std::int64_t seq, std::string_view channel, Time now,
                                   const char* type_name) {
  const std::string who = std::string(type_name) + " from " + std::to_string(sender) + " on " +
                          std::string(channel) + ": ";
  const Duration age = now - from_utime(utime);
  if (age > window_ || -age > window_) {
    return Verification{Verdict::kStale, who + "timestamp is " + std::to_string(to_seconds(age)) +
                                             " s from the receiver's clock (window " +
                                             std::to_string(to_seconds(window_)) + " s)"};
  }
  auto key = std::make_tuple(sender, type_hash, std::string(channel));
  auto it = last_.find(key);
  const auto stamp = std::make_pair(utime, seq);
  if (it != last_.end() && stamp <= it->second) {
    return Verification{Verdict::kReplayed, who + "replayed or out of order (utime " +
                                                std::to_string(utime) + ", seq " +
                                                std::to_string(seq) + " not after utime " +
                                                std::to_string(it->second.first) + ", seq " +
                                                std::to_string(it->second.second) + ")"};
  }
  last_[key] = stamp;
  return Verification{Verdict::kAccepted, ""};
}

}  // namespace aerie
