#include "protocol/rtcm3.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace aerie::rtcm3 {
namespace {

constexpr std::uint32_t kPoly = 0x1864CFB;

// Slicing-by-8 tables of CRC-24Q run in the top 24 bits of a 32-bit register (polynomial
// kPoly << 8), so eight input bytes cost eight table look-ups and no per-bit work.
// kTables[0][b] is the CRC register after byte b alone; kTables[k][b] is that register advanced
// by k more zero bytes.
using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

constexpr Tables make_tables() {
  Tables t{};
  constexpr std::uint32_t poly = kPoly << 8;
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i << 24;
    for (int b = 0; b < 8; ++b) c = (c & 0x80000000u) ? (c << 1) ^ poly : c << 1;
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::uint32_t i = 0; i < 256; ++i) {
      t[k][i] = (t[k - 1][i] << 8) ^ t[0][t[k - 1][i] >> 24];
    }
  }
  return t;
}

constexpr Tables kTables = make_tables();

std::size_t length_field(const std::uint8_t* header) {
  return (static_cast<std::size_t>(header[1] & 0x03) << 8) | header[2];
}

}  // namespace

std::uint32_t crc24q(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  std::uint32_t c = (crc & 0xFFFFFF) << 8;
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  const auto& t = kTables;
  while (n >= 8) {
    c ^= (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
    c = t[7][c >> 24] ^ t[6][(c >> 16) & 0xFF] ^ t[5][(c >> 8) & 0xFF] ^ t[4][c & 0xFF] ^
        t[3][p[4]] ^ t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
    p += 8;
    n -= 8;
  }
  for (; n > 0; --n, ++p) c = (c << 8) ^ t[0][(c >> 24) ^ *p];
  return c >> 8;
}

std::vector<std::uint8_t> build_frame(std::span<const std::uint8_t> payload) {
  if (payload.size() > kMaxPayloadBytes) {
    throw std::invalid_argument("rtcm3::build_frame: payload of " + std::to_string(payload.size()) +
                                " bytes exceeds the " + std::to_string(kMaxPayloadBytes) +
                                "-byte maximum");
  }
  std::vector<std::uint8_t> frame(kHeaderBytes + payload.size() + kCrcBytes);
  frame[0] = kPreamble;
  frame[1] = static_cast<std::uint8_t>(payload.size() >> 8);
  frame[2] = static_cast<std::uint8_t>(payload.size() & 0xFF);
  std::copy(payload.begin(), payload.end(), frame.begin() + kHeaderBytes);
  const std::uint32_t crc = crc24q(std::span(frame).first(kHeaderBytes + payload.size()));
  const std::size_t c = kHeaderBytes + payload.size();
  frame[c] = static_cast<std::uint8_t>(crc >> 16);
  frame[c + 1] = static_cast<std::uint8_t>(crc >> 8);
  frame[c + 2] = static_cast<std::uint8_t>(crc);
  return frame;
}

std::span<const std::uint8_t> payload_of(std::span<const std::uint8_t> frame) {
  return frame.subspan(kHeaderBytes, frame.size() - kHeaderBytes - kCrcBytes);
}

std::optional<int> message_type(std::span<const std::uint8_t> frame) {
  if (frame.size() < kHeaderBytes + kCrcBytes || frame[0] != kPreamble) return std::nullopt;
  const std::size_t len = length_field(frame.data());
  if (frame.size() != len + kHeaderBytes + kCrcBytes || len < 2) return std::nullopt;
  return (static_cast<int>(frame[3]) << 4) | (frame[4] >> 4);
}

std::size_t Framer::scan(std::span<const std::uint8_t> data, bool at_end,
                         const FrameHandler& on_frame, std::size_t& found) {
  const std::uint8_t* p = data.data();
  const std::size_t n = data.size();
  std::size_t i = 0;
  while (i < n) {
    if (p[i] != kPreamble) {
      const void* next = std::memchr(p + i, kPreamble, n - i);
      const std::size_t j =
          next == nullptr ? n
                          : static_cast<std::size_t>(static_cast<const std::uint8_t*>(next) - p);
      stats_.skipped_bytes += j - i;
      i = j;
      continue;
    }
    const std::size_t left = n - i;
    if (left < kHeaderBytes) {
      if (!at_end) break;
      ++stats_.skipped_bytes;
      ++i;
      continue;
    }
    if ((p[i + 1] & 0xFC) != 0) {  // reserved bits set: not a frame
      ++stats_.skipped_bytes;
      ++i;
      continue;
    }
    const std::size_t len = length_field(p + i);
    const std::size_t total = kHeaderBytes + len + kCrcBytes;
    if (left < total) {
      if (!at_end) break;
      ++stats_.skipped_bytes;
      ++i;
      continue;
    }
    const std::uint32_t crc = crc24q(std::span(p + i, kHeaderBytes + len));
    const std::uint8_t* c = p + i + kHeaderBytes + len;
    const std::uint32_t got =
        (static_cast<std::uint32_t>(c[0]) << 16) | (static_cast<std::uint32_t>(c[1]) << 8) | c[2];
    if (crc != got) {
      ++stats_.crc_errors;
      ++stats_.skipped_bytes;
      ++i;
      continue;
    }
    ++stats_.frames;
    stats_.frame_bytes += total;
    ++found;
    on_frame(std::span(p + i, total));
    i += total;
  }
  return i;
}

std::size_t Framer::feed(std::span<const std::uint8_t> bytes, const FrameHandler& on_frame) {
  stats_.bytes_in += bytes.size();
  std::size_t found = 0;
  if (buffer_.empty()) {
    // Common case: scan the caller's bytes in place, keep only an incomplete tail.
    const std::size_t done = scan(bytes, false, on_frame, found);
    buffer_.assign(bytes.begin() + static_cast<std::ptrdiff_t>(done), bytes.end());
    return found;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  const std::size_t done = scan(buffer_, false, on_frame, found);
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(done));
  return found;
}

std::size_t Framer::finish(const FrameHandler& on_frame) {
  std::size_t found = 0;
  scan(buffer_, true, on_frame, found);
  buffer_.clear();
  return found;
}

void Framer::discard_pending() {
  stats_.skipped_bytes += buffer_.size();
  buffer_.clear();
}

}  // namespace aerie::rtcm3
