#include "protocol/rtcm3.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace aerie::rtcm3 {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes read_capture(const std::string& name) {
  const std::string path = std::string(AERIE_SOURCE_DIR) + "/tests/data/rtcm/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

// Feeds `stream` in chunks whose sizes come from `chunk` (0 = whole), then finishes.
template <class ChunkFn>
std::vector<Bytes> frame_all(Framer& framer, const Bytes& stream, ChunkFn chunk) {
  std::vector<Bytes> frames;
  const auto keep = [&](std::span<const std::uint8_t> f) {
    frames.emplace_back(f.begin(), f.end());
  };
  std::size_t i = 0;
  while (i < stream.size()) {
    const std::size_t n = std::min(chunk(), stream.size() - i);
    framer.feed(std::span(stream).subspan(i, n), keep);
    i += n;
  }
  framer.finish(keep);
  return frames;
}

std::vector<Bytes> frame_whole(const Bytes& stream, FramerStats* stats = nullptr) {
  Framer framer;
  auto frames = frame_all(framer, stream, [&] { return stream.size(); });
  if (stats != nullptr) *stats = framer.stats();
  return frames;
}

// Bytes skipped before the last valid frame: what tests/data/rtcm/README.md calls "bytes outside
// frames" (it leaves out a trailing newline after the last frame, which the framer also skips).
std::uint64_t skipped_before_last_frame(const Bytes& stream, std::size_t chunk) {
  Framer framer;
  std::uint64_t skipped = 0;
  const auto note = [&](std::span<const std::uint8_t>) { skipped = framer.stats().skipped_bytes; };
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    framer.feed(std::span(stream).subspan(i, std::min(chunk, stream.size() - i)), note);
  }
  framer.finish(note);
  return skipped;
}

struct Capture {
  const char* name;
  std::uint64_t frames;
  std::uint64_t outside;   // bytes before and between frames, per the data README
  std::uint64_t trailing;  // bytes after the last frame (a newline)
  std::uint64_t crc_errors;
};

class Captures : public ::testing::TestWithParam<Capture> {};

TEST_P(Captures, WholeStreamGivesTheReferenceCounts) {
  const Capture c = GetParam();
  const Bytes stream = read_capture(c.name);
  FramerStats st;
  const auto frames = frame_whole(stream, &st);
  EXPECT_EQ(frames.size(), c.frames);
  EXPECT_EQ(st.frames, c.frames);
  EXPECT_EQ(skipped_before_last_frame(stream, stream.size()), c.outside);
  EXPECT_EQ(st.skipped_bytes, c.outside + c.trailing);
  EXPECT_EQ(st.crc_errors, c.crc_errors);
  EXPECT_EQ(st.bytes_in, stream.size());
  EXPECT_EQ(st.frame_bytes + st.skipped_bytes, stream.size());
  for (const auto& f : frames) {
    EXPECT_EQ(f[0], kPreamble);
    EXPECT_EQ(crc24q(std::span(f).first(f.size() - 3)), (std::uint32_t{f[f.size() - 3]} << 16) |
                                                            (std::uint32_t{f[f.size() - 2]} << 8) |
                                                            f[f.size() - 1]);
  }
}

TEST_P(Captures, RandomChunksGiveTheSameFramesInOrder) {
  const Capture c = GetParam();
  const Bytes stream = read_capture(c.name);
  const auto reference = frame_whole(stream);
  for (std::uint32_t seed : {1u, 2u, 3u, 42u, 1234u}) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> size(1, 2500);
    Framer framer;
    const auto frames = frame_all(framer, stream, [&] { return size(rng); });
    EXPECT_EQ(frames, reference) << "seed " << seed;
    EXPECT_EQ(framer.stats().skipped_bytes, c.outside + c.trailing) << "seed " << seed;
    EXPECT_EQ(framer.pending(), 0u);
  }
  Framer bytewise;
  EXPECT_EQ(frame_all(bytewise, stream, [] { return std::size_t{1}; }), reference);
  EXPECT_EQ(bytewise.stats().skipped_bytes, c.outside + c.trailing);
  EXPECT_EQ(skipped_before_last_frame(stream, 1), c.outside);
  EXPECT_EQ(skipped_before_last_frame(stream, 333), c.outside);
}

TEST_P(Captures, GarbageBetweenFramesIsSkippedAndCounted) {
  const Capture c = GetParam();
  const auto reference = frame_whole(read_capture(c.name));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> len(0, 40);
  Bytes stream;
  std::uint64_t garbage = 0;
  const auto add_garbage = [&] {
    const int n = len(rng);
    for (int i = 0; i < n; ++i) {
      // Plenty of false preambles, some with a plausible header.
      const int r = byte(rng);
      if (r < 40) {
        stream.push_back(kPreamble);
      } else if (r < 50) {
        stream.push_back(kPreamble);
        stream.push_back(0x00);
        ++garbage;
        ++i;
      } else {
        stream.push_back(static_cast<std::uint8_t>(byte(rng)));
      }
      ++garbage;
    }
  };
  for (const auto& f : reference) {
    add_garbage();
    stream.insert(stream.end(), f.begin(), f.end());
  }
  add_garbage();
  std::uniform_int_distribution<std::size_t> size(1, 700);
  Framer framer;
  const auto frames = frame_all(framer, stream, [&] { return size(rng); });
  EXPECT_EQ(frames, reference);
  EXPECT_EQ(framer.stats().skipped_bytes, garbage);
  if (reference.size() > 10) {
    EXPECT_GT(framer.stats().crc_errors, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Rtcm3, Captures,
                         ::testing::Values(Capture{"bend_rtcm32.rtcm3", 192, 344, 0, 0},
                                           Capture{"bend_orgn.rtcm3", 100, 33, 1, 0},
                                           Capture{"standard_examples.rtcm3", 2, 1, 1, 0}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           return n.substr(0, n.find('.'));
                         });

TEST(Rtcm3, Crc24qCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(crc24q(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0xCDE703u);
  // Continuing a CRC over a split input gives the CRC of the whole.
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(crc24q(std::span(p + 4, 5), crc24q(std::span(p, 4))), 0xCDE703u);
}

TEST(Rtcm3, Crc24qMatchesTheBitwiseDefinition) {
  const auto bitwise = [](const Bytes& data) {
    std::uint32_t crc = 0;
    for (const std::uint8_t b : data) {
      crc ^= std::uint32_t{b} << 16;
      for (int i = 0; i < 8; ++i) {
        crc <<= 1;
        if (crc & 0x1000000) crc ^= 0x1864CFB;
      }
    }
    return crc & 0xFFFFFF;
  };
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t len = 0; len < 100; ++len) {
    Bytes data(len);
    for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
    ASSERT_EQ(crc24q(data), bitwise(data)) << "length " << len;
  }
}

TEST(Rtcm3, StandardExamplesAreTypes1029And1005) {
  const auto frames = frame_whole(read_capture("standard_examples.rtcm3"));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(message_type(frames[0]), 1029);
  EXPECT_EQ(message_type(frames[1]), 1005);
}

TEST(Rtcm3, CaptureTypesAreTheDocumentedOnes) {
  std::set<int> types;
  for (const auto& f : frame_whole(read_capture("bend_orgn.rtcm3"))) types.insert(*message_type(f));
  EXPECT_EQ(types, (std::set<int>{1004, 1006, 1008, 1012, 1013, 1029, 1033, 1230}));
}

TEST(Rtcm3, TruncatedFinalFrameStaysPending) {
  const auto frames = frame_whole(read_capture("standard_examples.rtcm3"));
  Bytes stream = frames[0];
  stream.insert(stream.end(), frames[1].begin(), frames[1].end() - 1);
  Framer framer;
  std::vector<Bytes> got;
  const auto keep = [&](std::span<const std::uint8_t> f) { got.emplace_back(f.begin(), f.end()); };
  EXPECT_EQ(framer.feed(stream, keep), 1u);
  EXPECT_EQ(framer.pending(), frames[1].size() - 1);
  EXPECT_EQ(framer.stats().skipped_bytes, 0u);
  const std::uint8_t last = frames[1].back();
  EXPECT_EQ(framer.feed(std::span(&last, 1), keep), 1u);
  EXPECT_EQ(got, frames);
  EXPECT_EQ(framer.pending(), 0u);

  // At the end of the stream an incomplete frame is skipped, not emitted.
  Framer ended;
  ended.feed(std::span(frames[1]).first(10), keep);
  EXPECT_EQ(ended.finish(keep), 0u);
  EXPECT_EQ(ended.stats().skipped_bytes, 10u);
  EXPECT_EQ(ended.pending(), 0u);
}

TEST(Rtcm3, FalseCandidateAdvancesByOneByteNotItsLength) {
  const auto frames = frame_whole(read_capture("standard_examples.rtcm3"));
  // A false header claiming 1000 bytes, right before a real frame: the real frame must come out
  // as soon as the false candidate can be checked, and at the end of stream without it.
  Bytes stream = {kPreamble, 0x03, 0xE8};
  stream.insert(stream.end(), frames[1].begin(), frames[1].end());
  {
    Framer framer;
    std::size_t n = framer.feed(stream, [](auto) {});
    EXPECT_EQ(n, 0u);  // still waiting: the candidate might be real
    n = framer.finish(
        [&](std::span<const std::uint8_t> f) { EXPECT_EQ(Bytes(f.begin(), f.end()), frames[1]); });
    EXPECT_EQ(n, 1u);
    EXPECT_EQ(framer.stats().skipped_bytes, 3u);
  }
  {
    Framer framer;
    Bytes longer = stream;
    for (int i = 0; i < 30; ++i) longer.insert(longer.end(), frames[0].begin(), frames[0].end());
    std::size_t n = framer.feed(longer, [](auto) {});
    // 1000 + 6 bytes are there now: the false candidate fails its CRC, everything is found.
    EXPECT_EQ(n, 31u);
    EXPECT_EQ(framer.stats().crc_errors, 1u);
  }
}

TEST(Rtcm3, EveryOneByteCorruptionIsCaught) {
  const auto orgn = frame_whole(read_capture("bend_orgn.rtcm3"));
  const auto examples = frame_whole(read_capture("standard_examples.rtcm3"));
  const Bytes good = examples[0];
  for (const Bytes& frame : {examples[1], orgn[3]}) {
    for (std::size_t pos = 0; pos < frame.size(); ++pos) {
      for (int x = 1; x < 256; ++x) {
        Bytes stream = frame;
        stream[pos] ^= static_cast<std::uint8_t>(x);
        stream.insert(stream.end(), good.begin(), good.end());
        Framer framer;
        std::vector<Bytes> got;
        const auto keep = [&](std::span<const std::uint8_t> f) {
          got.emplace_back(f.begin(), f.end());
        };
        framer.feed(stream, keep);
        framer.finish(keep);
        ASSERT_EQ(got.size(), 1u) << "byte " << pos << " xor " << x;
        ASSERT_EQ(got[0], good) << "byte " << pos << " xor " << x;
      }
    }
  }
}

TEST(Rtcm3, BuilderRoundTripsThroughTheFramer) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> len(0, kMaxPayloadBytes);
  std::vector<Bytes> payloads;
  Bytes stream;
  for (int i = 0; i < 200; ++i) {
    Bytes p(i == 0 ? 0 : i == 1 ? kMaxPayloadBytes : len(rng));
    for (auto& b : p) b = static_cast<std::uint8_t>(byte(rng));
    if (p.size() >= 2) {  // message type 1077
      p[0] = 1077 >> 4;
      p[1] = static_cast<std::uint8_t>(((1077 & 0xF) << 4) | (p[1] & 0x0F));
    }
    const Bytes f = build_frame(p);
    EXPECT_EQ(f.size(), p.size() + 6);
    stream.insert(stream.end(), f.begin(), f.end());
    payloads.push_back(std::move(p));
  }
  std::uniform_int_distribution<std::size_t> size(1, 3000);
  Framer framer;
  const auto frames = frame_all(framer, stream, [&] { return size(rng); });
  ASSERT_EQ(frames.size(), payloads.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto p = payload_of(frames[i]);
    EXPECT_EQ(Bytes(p.begin(), p.end()), payloads[i]);
    if (payloads[i].size() >= 2) {
      EXPECT_EQ(message_type(frames[i]), 1077);
    } else {
      EXPECT_EQ(message_type(frames[i]), std::nullopt);
    }
  }
  EXPECT_EQ(framer.stats().skipped_bytes, 0u);
  EXPECT_EQ(framer.stats().crc_errors, 0u);
}

TEST(Rtcm3, BuilderRefusesAnOversizedPayload) {
  const Bytes p(kMaxPayloadBytes + 1);
  EXPECT_THROW(build_frame(p), std::invalid_argument);
}

TEST(Rtcm3, MessageTypeOfSomethingThatIsNotAFrame) {
  EXPECT_EQ(message_type(Bytes{}), std::nullopt);
  EXPECT_EQ(message_type(Bytes{0xD3, 0x00, 0x05, 1, 2, 3}), std::nullopt);  // length disagrees
}

}  // namespace
}  // namespace aerie::rtcm3
