#include "protocol/rtcm3.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace aerie::rtcm3 {
namespace {

constexpr std::uint32_t kPoly = 0x1864CFB;

constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i << 16;
    for (int b = 0; b < 8; ++b) {
      c <<= 1;
      if (c & 0x1000000) c ^= kPoly;
    }
    t[i] = c & 0xFFFFFF;
  }
  return t;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

std::size_t length_field(const std::uint8_t* header) {
  return (static_cast<std::size_t>(header[1] & 0x03) << 8) | header[2];
}

}  // namespace

std::uint32_t crc24q(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  crc &= 0xFFFFFF;
  for (const std::uint8_t b : bytes) {
    crc = ((crc << 8) & 0xFFFFFF) ^ kTable[((crc >> 16) ^ b) & 0xFF];
  }
  return crc;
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
