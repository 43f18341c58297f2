// The Ed25519 keys of a node (RFC 8032, through OpenSSL's EVP): each node signs with its own
// private key, kept in a file of its own readable by its owner only; everyone else knows its
// public key from the fleet file (protocol/roster.hpp) and can check its signatures, not make
// them.
//
// Private key file: PKCS#8 PEM ("-----BEGIN PRIVATE KEY-----"), as `openssl genpkey -algorithm
// ed25519` writes it; `aerie keygen` writes one. Public key text: the 32 raw bytes as 64 hex
// digits. Key bytes are never logged, echoed in errors, or left in freed memory by this code.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

struct evp_pkey_st;

namespace aerie {

inline constexpr std::size_t kPublicKeyBytes = 32;
inline constexpr std::size_t kSignatureBytes = 64;
// A private key file larger than this is refused unread (a PEM Ed25519 key is 119 bytes).
inline constexpr std::size_t kMaxKeyFileBytes = 4096;

using Signature = std::array<std::uint8_t, kSignatureBytes>;

class PublicKey {
 public:
  // No key: verifies nothing.
  PublicKey() = default;
  // @throws std::invalid_argument unless `hex` is 64 hex digits of a valid Ed25519 key.
  static PublicKey from_hex(std::string_view hex);
  static PublicKey from_bytes(std::span<const std::uint8_t, kPublicKeyBytes> bytes);

  const std::array<std::uint8_t, kPublicKeyBytes>& bytes() const { return bytes_; }
  std::string hex() const;
  // True when `signature` is the Ed25519 signature of `data` under this key.
  bool verify(std::span<const std::uint8_t> data, const Signature& signature) const;

  bool operator==(const PublicKey& o) const { return bytes_ == o.bytes_; }

 private:
  std::array<std::uint8_t, kPublicKeyBytes> bytes_{};
  std::shared_ptr<evp_pkey_st> pkey_;  // parsed once, shared by copies
};

class PrivateKey {
 public:
  // A new random key (OpenSSL's CSPRNG). @throws std::runtime_error when key generation fails.
  static PrivateKey generate();
  // The key of a 32-byte seed (RFC 8032's private key): deterministic, for simulated runs and
  // tests only, never for a real fleet.
  static PrivateKey from_seed(std::span<const std::uint8_t, 32> seed);
  // Reads a private key file. @throws std::runtime_error "FILE: what is wrong" when the file is
  // missing, not a regular file, readable or writable by group or others (mode & 077 != 0: the
  // message says to chmod 600), larger than kMaxKeyFileBytes, not a PEM private key, or not an
  // Ed25519 key. The file's bytes are never echoed.
  static PrivateKey load(const std::filesystem::path& file);

  // Writes the key as PKCS#8 PEM, mode 0600, atomically (protocol/atomic_file.hpp).
  // @throws std::runtime_error when the file cannot be written.
  void save(const std::filesystem::path& file) const;

  const PublicKey& public_key() const { return public_key_; }
  // The Ed25519 signature of `data`. @throws std::runtime_error when OpenSSL fails.
  Signature sign(std::span<const std::uint8_t> data) const;

 private:
  PrivateKey(std::shared_ptr<evp_pkey_st> pkey);
  std::shared_ptr<evp_pkey_st> pkey_;
  PublicKey public_key_;
};

}  // namespace aerie
