// The RTCM 3 framer on a byte stream as a correction source delivers it, in chunks of any size:
// every frame it hands over is whole (length field, CRC-24Q) and typed, and chunking does not
// change which frames are found.
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz/fuzz_check.hpp"
#include "protocol/rtcm3.hpp"

namespace {

using Frames = std::vector<std::vector<std::uint8_t>>;

void check_frame(std::span<const std::uint8_t> frame) {
  AERIE_FUZZ_CHECK(frame.size() >= 6 && frame.size() <= 1029, "a frame's size");
  AERIE_FUZZ_CHECK(frame[0] == 0xD3, "a frame starts with the preamble");
  const std::span<const std::uint8_t> payload = aerie::rtcm3::payload_of(frame);
  AERIE_FUZZ_CHECK(payload.size() + 6 == frame.size(), "a frame's length field");
  const std::uint32_t crc = aerie::rtcm3::crc24q(frame.first(frame.size() - 3));
  const std::uint32_t sent = (std::uint32_t{frame[frame.size() - 3]} << 16) |
                             (std::uint32_t{frame[frame.size() - 2]} << 8) | frame.back();
  AERIE_FUZZ_CHECK(crc == sent, "a frame's CRC");
  if (payload.size() >= 2) {
    AERIE_FUZZ_CHECK(aerie::rtcm3::message_type(frame).has_value(), "a frame's message type");
  }
}

Frames run(const std::vector<std::span<const std::uint8_t>>& pieces) {
  Frames frames;
  aerie::rtcm3::Framer framer;
  const auto take = [&](std::span<const std::uint8_t> f) {
    check_frame(f);
    frames.emplace_back(f.begin(), f.end());
  };
  for (const auto& p : pieces) framer.feed(p, take);
  framer.finish(take);
  AERIE_FUZZ_CHECK(framer.pending() == 0, "nothing is pending after the end of the stream");
  return frames;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  if (input.empty()) return 0;
  const Frames chunked = run(aerie::fuzz::chunks(input));
  const Frames whole = run({input.subspan(1)});
  AERIE_FUZZ_CHECK(chunked == whole, "the frames found do not depend on the chunks");
  return 0;
}
