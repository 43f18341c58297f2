// RTCM 3 transport layer (RTCM 10403.x, section 4): CRC-24Q, a streaming framer, a frame
// builder and message-type extraction. Frames only; the messages inside are not decoded.
//
// A frame on the wire:
//   byte 0      preamble 0xD3
//   byte 1..2   6 reserved bits (zero), then the 10-bit payload length L (0..1023) [bytes]
//   byte 3..    L payload bytes; the first 12 bits are the message type (1005, 1077, ...)
//   last 3      CRC-24Q over bytes 0 .. 3+L-1, most significant byte first
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace aerie::rtcm3 {

inline constexpr std::uint8_t kPreamble = 0xD3;
inline constexpr std::size_t kHeaderBytes = 3;
inline constexpr std::size_t kCrcBytes = 3;
inline constexpr std::size_t kMaxPayloadBytes = 1023;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;

// CRC-24Q (polynomial 0x1864CFB, initial value 0, no reflection, no final xor) of `bytes`,
// in the low 24 bits. `crc` continues a CRC over earlier bytes.
std::uint32_t crc24q(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

// Frames `payload`: preamble, length, payload, CRC-24Q.
// @throws std::invalid_argument when the payload is longer than kMaxPayloadBytes.
std::vector<std::uint8_t> build_frame(std::span<const std::uint8_t> payload);

// The payload of a complete frame (as the framer emits or build_frame returns).
// @pre `frame` is a complete frame: at least 6 bytes, its length field agreeing with its size.
std::span<const std::uint8_t> payload_of(std::span<const std::uint8_t> frame);

// Message type of a complete frame: the first 12 bits of its payload; nullopt when the payload
// is shorter than 2 bytes (it then carries no type) or `frame` is not a whole frame.
std::optional<int> message_type(std::span<const std::uint8_t> frame);

// What a framer has seen since construction (or reset()).
struct FramerStats {
  std::uint64_t bytes_in = 0;       // [bytes] fed
  std::uint64_t frames = 0;         // valid frames emitted
  std::uint64_t frame_bytes = 0;    // [bytes] in valid frames
  std::uint64_t skipped_bytes = 0;  // [bytes] passed over outside any valid frame
  std::uint64_t crc_errors = 0;     // candidate frames (preamble, zero bits, whole) with a bad CRC
};

// Streaming framer. Feed byte chunks of any size, in stream order; every complete frame with a
// valid CRC is handed out once, in order. Resynchronisation is byte by byte: a byte that does
// not start a frame is skipped, and a candidate whose CRC fails advances by one byte (not by
// its claimed length), so a real frame hidden behind a false preamble is still found. A
// candidate that is not yet complete waits for more bytes (at most kMaxFrameBytes stay
// pending). Not thread-safe; no allocation per frame once the buffer has grown.
class Framer {
 public:
  // Called for each valid frame; the view is valid during the call only.
  using FrameHandler = std::function<void(std::span<const std::uint8_t> frame)>;

  // Scans `bytes` after what is pending and calls `on_frame` for each complete valid frame.
  // Returns the number of frames found. `on_frame` must not call feed() on this framer.
  std::size_t feed(std::span<const std::uint8_t> bytes, const FrameHandler& on_frame);

  // End of stream: scans what is pending without waiting for more bytes, so frames behind an
  // incomplete candidate are still found; whatever is left is counted as skipped. The framer
  // is empty afterwards and can be fed a new stream.
  std::size_t finish(const FrameHandler& on_frame);

  // Drops what is pending (counted as skipped), e.g. when a source reconnects mid-frame.
  void discard_pending();

  // [bytes] held back waiting for the rest of a candidate frame.
  std::size_t pending() const { return buffer_.size(); }
  const FramerStats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

 private:
  // Scans `data`; returns how many leading bytes are done with (the rest is an incomplete
  // candidate, unless `at_end`).
  std::size_t scan(std::span<const std::uint8_t> data, bool at_end, const FrameHandler& on_frame,
                   std::size_t& found);

  std::vector<std::uint8_t> buffer_;  // pending: an incomplete candidate frame, < kMaxFrameBytes
  FramerStats stats_;
};

}  // namespace aerie::rtcm3
