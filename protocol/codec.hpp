// Encoding and decoding of LCM message types to and from bytes.
#pragma once

#include <cstdint>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "protocol/expected.hpp"

namespace aerie {

// An LCM-generated message type.
template <class T>
concept LcmMessage = requires(T m, const T cm, void* buf, const void* cbuf, int n) {
  { cm.encode(buf, n, n) } -> std::same_as<int>;
  { m.decode(cbuf, n, n) } -> std::same_as<int>;
  { cm.getEncodedSize() } -> std::same_as<int>;
  { T::getTypeName() } -> std::convertible_to<const char*>;
};

// Encodes msg with its type fingerprint, as LCM puts it on the wire.
// @throws std::invalid_argument when an array holds fewer elements than its length field says
//         (extra elements beyond the length are not sent).
template <LcmMessage T>
std::vector<std::uint8_t> encode(const T& msg) {
  const auto fail = [] {
    return std::invalid_argument(std::string("cannot encode ") + T::getTypeName() +
                                 ": an array holds fewer elements than its length field");
  };
  try {
    const int size = msg.getEncodedSize();
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    if (msg.encode(bytes.data(), 0, size) != size) throw fail();
    return bytes;
  } catch (const std::length_error&) {
    throw fail();
  } catch (const std::out_of_range&) {
    throw fail();
  }
}

// Decodes bytes into a T. Never throws and never reads outside `bytes`: truncated, corrupt or
// foreign bytes give an Error that names the type and what went wrong.
template <LcmMessage T>
Expected<T> decode(std::span<const std::uint8_t> bytes) {
  T msg;
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) {
    return Error{std::string(T::getTypeName()) + ": message too large"};
  }
  const int size = static_cast<int>(bytes.size());
  int used = -1;
  try {
    used = msg.decode(bytes.data(), 0, size);
  } catch (const std::bad_alloc&) {
    return Error{std::string(T::getTypeName()) + ": out of memory while decoding"};
  } catch (const std::exception& e) {
    return Error{std::string(T::getTypeName()) + ": " + e.what()};
  }
  if (used < 0) {
    return Error{std::string(T::getTypeName()) + ": " + std::to_string(size) +
                 " bytes are not a valid encoding (wrong type fingerprint or truncated)"};
  }
  if (used != size) {
    return Error{std::string(T::getTypeName()) + ": " + std::to_string(size - used) +
                 " trailing bytes after the message"};
  }
  return msg;
}

}  // namespace aerie
