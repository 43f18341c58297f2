#include "protocol/node_key.hpp"

#include "protocol/input_error.hpp"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "protocol/atomic_file.hpp"

namespace aerie {

namespace {

std::shared_ptr<evp_pkey_st> own(EVP_PKEY* p) { return {p, EVP_PKEY_free}; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Bytes of a file of at most kMaxKeyFileBytes, read through one descriptor (so the mode checked
// is the mode of the file read).
std::string read_key_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    throw InputError(name + ": cannot open the key file (" + std::strerror(errno) + ")");
  }
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(name + ": cannot stat the key file");
  if (!S_ISREG(st.st_mode)) throw InputError(name + ": the key file is not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw InputError(name + ": the private key file is accessible by group or others (mode " +
                     mode + "); refusing it: chmod 600 " + name);
  }
  if (static_cast<std::size_t>(st.st_size) > kMaxKeyFileBytes) {
    throw InputError(name + ": the key file is " + std::to_string(st.st_size) +
                     " bytes; a private key file has at most " + std::to_string(kMaxKeyFileBytes));
  }
  std::string text(kMaxKeyFileBytes + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(name + ": cannot read the key file");
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > kMaxKeyFileBytes) {
    OPENSSL_cleanse(text.data(), text.size());
    throw InputError(name + ": the key file grew past " + std::to_string(kMaxKeyFileBytes) +
                     " bytes while read");
  }
  text.resize(got);
  return text;
}

}  // namespace

PublicKey PublicKey::from_bytes(std::span<const std::uint8_t, kPublicKeyBytes> bytes) {
  PublicKey k;
  std::copy(bytes.begin(), bytes.end(), k.bytes_.begin());
  k.pkey_ = own(EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr, bytes.data(), bytes.size()));
  if (!k.pkey_) throw std::invalid_argument("not a valid Ed25519 public key");
  return k;
}

PublicKey PublicKey::from_hex(std::string_view hex) {
  if (hex.size() != 2 * kPublicKeyBytes) {
    throw std::invalid_argument("an Ed25519 public key is " + std::to_string(2 * kPublicKeyBytes) +
                                " hex digits, not " + std::to_string(hex.size()));
  }
  std::array<std::uint8_t, kPublicKeyBytes> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const int hi = hex_value(hex[2 * i]), lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      throw std::invalid_argument("not a hex digit at position " +
                                  std::to_string(2 * i + (hi < 0 ? 1 : 2)));
    }
    bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return from_bytes(bytes);
}

std::string PublicKey::hex() const {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : bytes_) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

bool PublicKey::verify(std::span<const std::uint8_t> data, const Signature& signature) const {
  if (!pkey_) return false;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  if (ctx == nullptr) return false;
  const bool ok =
      EVP_DigestVerifyInit(ctx, nullptr, nullptr, nullptr, pkey_.get()) == 1 &&
      EVP_DigestVerify(ctx, signature.data(), signature.size(), data.data(), data.size()) == 1;
  EVP_MD_CTX_free(ctx);
  return ok;
}

PrivateKey::PrivateKey(std::shared_ptr<evp_pkey_st> pkey)
    : pkey_(std::move(pkey)), public_key_([&] {
        std::array<std::uint8_t, kPublicKeyBytes> pub{};
        std::size_t len = pub.size();
        if (EVP_PKEY_get_raw_public_key(pkey_.get(), pub.data(), &len) != 1 || len != pub.size())
          throw std::runtime_error("cannot read the public half of an Ed25519 key");
        return PublicKey::from_bytes(pub);
      }()) {}

PrivateKey PrivateKey::generate() {
  EVP_PKEY* p = nullptr;
  EVP_PKEY_CTX* ctx = EVP_PKEY_CTX_new_id(EVP_PKEY_ED25519, nullptr);
  const bool ok = ctx != nullptr && EVP_PKEY_keygen_init(ctx) == 1 && EVP_PKEY_keygen(ctx, &p) == 1;
  EVP_PKEY_CTX_free(ctx);
  if (!ok || p == nullptr) throw std::runtime_error("OpenSSL could not generate an Ed25519 key");
  return PrivateKey(own(p));
}

PrivateKey PrivateKey::from_seed(std::span<const std::uint8_t, 32> seed) {
  EVP_PKEY* p = EVP_PKEY_new_raw_private_key(EVP_PKEY_ED25519, nullptr, seed.data(), seed.size());
  if (p == nullptr) throw std::runtime_error("OpenSSL refused an Ed25519 seed");
  return PrivateKey(own(p));
}

PrivateKey PrivateKey::load(const std::filesystem::path& file) {
  std::string text = read_key_file(file);
  BIO* bio = BIO_new_mem_buf(text.data(), static_cast<int>(text.size()));
  EVP_PKEY* p = bio != nullptr ? PEM_read_bio_PrivateKey(bio, nullptr, nullptr, nullptr) : nullptr;
  BIO_free(bio);
  OPENSSL_cleanse(text.data(), text.size());
  if (p == nullptr) {
    throw InputError(file.string() + ": not a PEM private key (write one with aerie keygen)");
  }
  if (EVP_PKEY_id(p) != EVP_PKEY_ED25519) {
    EVP_PKEY_free(p);
    throw InputError(file.string() + ": not an Ed25519 key");
  }
  return PrivateKey(own(p));
}

void PrivateKey::save(const std::filesystem::path& file) const {
  BIO* bio = BIO_new(BIO_s_secmem());
  if (bio == nullptr ||
      PEM_write_bio_PrivateKey(bio, pkey_.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    BIO_free(bio);
    throw std::runtime_error(file.string() + ": cannot encode the private key");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  std::string text(data, static_cast<std::size_t>(n));
  BIO_free(bio);
  try {
    write_file_atomically(file, text, 0600);
  } catch (...) {
    OPENSSL_cleanse(text.data(), text.size());
    throw;
  }
  OPENSSL_cleanse(text.data(), text.size());
}

Signature PrivateKey::sign(std::span<const std::uint8_t> data) const {
  Signature sig{};
  std::size_t len = sig.size();
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok =
      ctx != nullptr && EVP_DigestSignInit(ctx, nullptr, nullptr, nullptr, pkey_.get()) == 1 &&
      EVP_DigestSign(ctx, sig.data(), &len, data.data(), data.size()) == 1 && len == sig.size();
  EVP_MD_CTX_free(ctx);
  if (!ok) throw std::runtime_error("Ed25519 signing failed");
  return sig;
}

}  // namespace aerie
