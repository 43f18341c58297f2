#include "protocol/rtcm_dedup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

namespace aerie {
namespace {

aerie_msgs::rtcm_t frame(std::int64_t relay_seq, std::int64_t utime, std::int8_t link,
                         std::int32_t sender = 0) {
  aerie_msgs::rtcm_t m{};
  m.header.sender = sender;
  m.header.utime = utime;
  m.relay_seq = relay_seq;
  m.link = link;
  return m;
}

constexpr std::int8_t kLcm = aerie_msgs::rtcm_t::LINK_LCM;
constexpr std::int8_t kUdp = aerie_msgs::rtcm_t::LINK_UDP_BROADCAST;

TEST(RtcmDedup, PassesEachFrameOnceFromEitherLink) {
  RtcmDedup d;
  for (int i = 1; i <= 100; ++i) {
    const bool udp_first = i % 3 == 0;
    EXPECT_TRUE(d.accept(frame(i, 1000 * i, udp_first ? kUdp : kLcm)));
    EXPECT_FALSE(d.accept(frame(i, 1000 * i, udp_first ? kLcm : kUdp)));
  }
  EXPECT_EQ(d.stats().passed, 100u);
  EXPECT_EQ(d.stats().duplicates, 100u);
}

TEST(RtcmDedup, OneLinkAloneLosesNothing) {
  RtcmDedup d;
  for (int i = 1; i <= 50; ++i) EXPECT_TRUE(d.accept(frame(i, 10 * i, kUdp)));
}

TEST(RtcmDedup, ToleratesReorderingWithinTheWindowSeeded) {
  // Both links deliver every frame, each link shuffled locally (within 20 positions), the two
  // interleaved at random: every frame passes exactly once.
  std::mt19937 rng(5);
  const int n = 2000;
  std::vector<aerie_msgs::rtcm_t> arrivals;
  for (std::int8_t link : {kLcm, kUdp}) {
    std::vector<aerie_msgs::rtcm_t> l;
    for (int i = 1; i <= n; ++i) l.push_back(frame(i, 100 * i, link));
    for (int i = 0; i + 20 < n; i += 20) std::shuffle(l.begin() + i, l.begin() + i + 20, rng);
    arrivals.insert(arrivals.end(), l.begin(), l.end());
  }
  // Interleave: stable merge by a jittered position.
  std::vector<std::pair<double, aerie_msgs::rtcm_t>> keyed;
  std::uniform_real_distribution<double> jitter(-10, 10);
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    keyed.emplace_back(static_cast<double>(i % n) + jitter(rng), arrivals[i]);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  RtcmDedup d(64);
  std::multiset<std::int64_t> passed;
  for (const auto& [k, m] : keyed) {
    if (d.accept(m)) passed.insert(m.relay_seq);
  }
  EXPECT_EQ(passed.size(), static_cast<std::size_t>(n));
  for (int i = 1; i <= n; ++i) EXPECT_EQ(passed.count(i), 1u) << i;
  EXPECT_EQ(d.stats().duplicates, static_cast<std::uint64_t>(n));
  EXPECT_EQ(d.stats().stale, 0u);
}

TEST(RtcmDedup, FramesOlderThanTheWindowAreStale) {
  RtcmDedup d(8);
  for (int i = 1; i <= 20; ++i) EXPECT_TRUE(d.accept(frame(i, 10 * i, kLcm)));
  EXPECT_FALSE(d.accept(frame(12, 120, kUdp)));  // 8 behind: outside the window
  EXPECT_FALSE(d.accept(frame(13, 130, kUdp)));  // inside the window, already passed
  EXPECT_EQ(d.stats().stale, 1u);
  EXPECT_EQ(d.stats().duplicates, 1u);
}

TEST(RtcmDedup, GapsThenLateArrivalsPass) {
  RtcmDedup d(16);
  EXPECT_TRUE(d.accept(frame(1, 10, kLcm)));
  EXPECT_TRUE(d.accept(frame(5, 50, kLcm)));  // 2..4 lost on LCM
  EXPECT_TRUE(d.accept(frame(3, 30, kUdp)));  // ...but UDP has them, late
  EXPECT_TRUE(d.accept(frame(2, 20, kUdp)));
  EXPECT_TRUE(d.accept(frame(4, 40, kUdp)));
  EXPECT_FALSE(d.accept(frame(5, 50, kUdp)));
}

TEST(RtcmDedup, RelayRestartIsDetected) {
  RtcmDedup d(1024);
  for (int i = 1; i <= 30; ++i) EXPECT_TRUE(d.accept(frame(i, 1'000'000 + i, kLcm)));
  // Relay restarted: relay_seq from 1 again, later utime; both links.
  for (int i = 1; i <= 30; ++i) {
    EXPECT_TRUE(d.accept(frame(i, 2'000'000 + i, kLcm))) << i;
    EXPECT_FALSE(d.accept(frame(i, 2'000'000 + i, kUdp))) << i;
  }
  EXPECT_EQ(d.stats().restarts, 1u);
  // A late copy from the old run is still refused.
  EXPECT_FALSE(d.accept(frame(10, 1'000'010, kUdp)));
}

TEST(RtcmDedup, SendersAreIndependent) {
  RtcmDedup d;
  EXPECT_TRUE(d.accept(frame(1, 10, kLcm, 0)));
  EXPECT_TRUE(d.accept(frame(1, 10, kLcm, 7)));
  EXPECT_FALSE(d.accept(frame(1, 10, kUdp, 7)));
}

TEST(RtcmDedup, RefusesInvalidSequenceAndWindow) {
  RtcmDedup d;
  EXPECT_FALSE(d.accept(frame(0, 10, kLcm)));
  EXPECT_EQ(d.stats().invalid, 1u);
  EXPECT_THROW(RtcmDedup(0), std::invalid_argument);
  EXPECT_THROW(RtcmDedup(16, 0), std::invalid_argument);
}

TEST(RtcmDedup, AHugeSequenceNumberDoesNotSilenceTheGenuineStream) {
  constexpr std::int32_t kRelay = 1000;
  RtcmDedup d;
  for (int i = 1; i <= 10; ++i) EXPECT_TRUE(d.accept(frame(i, 1'000 * i, kLcm, kRelay)));
  // One forged frame: relay_seq near the top, utime far in the future.
  EXPECT_TRUE(d.accept(frame(INT64_MAX / 2, INT64_MAX / 2, kLcm, kRelay)));
  int lost = 0, passed = 0;
  for (int i = 11; i <= 100; ++i) {
    const bool lcm = d.accept(frame(i, 1'000 * i, kLcm, kRelay));
    const bool udp = d.accept(frame(i, 1'000 * i, kUdp, kRelay));
    EXPECT_FALSE(lcm && udp) << i;  // never twice
    (lcm || udp ? passed : lost) += 1;
  }
  EXPECT_EQ(lost, RtcmDedup::kResyncAfter - 1);
  EXPECT_EQ(passed, 90 - lost);
  EXPECT_EQ(d.stats().resyncs, 1u);
}

TEST(RtcmDedup, LateCopiesAloneDoNotResync) {
  RtcmDedup d(8);
  for (int i = 1; i <= 40; ++i) EXPECT_TRUE(d.accept(frame(i, 10 * i, kLcm)));
  // Late copies, never a long rising run: 1, 2, 3, 1, 2, 3, ...
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(d.accept(frame(1 + (k * 7) % 3, 10, kUdp)));
  EXPECT_EQ(d.stats().resyncs, 0u);
  EXPECT_TRUE(d.accept(frame(41, 410, kLcm)));
}

TEST(RtcmDedup, SenderStateIsBoundedAndTheLeastRecentIsForgotten) {
  RtcmDedup d(1024, 4);
  constexpr std::int32_t kRelay = 1000;
  EXPECT_TRUE(d.accept(frame(1, 10, kLcm, kRelay)));
  // 20 000 forged sender ids, the genuine relay heard in between.
  for (std::int32_t id = 1; id <= 20'000; ++id) {
    d.accept(frame(1, 10, kLcm, -id));
    EXPECT_LE(d.senders(), 4u);
    if (id % 2 == 0) {
      const std::int64_t seq = 1 + id / 2;
      EXPECT_TRUE(d.accept(frame(seq, 10 * seq, kLcm, kRelay))) << id;
      EXPECT_FALSE(d.accept(frame(seq, 10 * seq, kUdp, kRelay))) << id;
    }
  }
  EXPECT_EQ(d.senders(), 4u);
  EXPECT_GT(d.stats().evicted, 19'000u);
}

}  // namespace
}  // namespace aerie
