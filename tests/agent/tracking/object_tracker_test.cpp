// The tracker: a static disc's track converges and keeps its id; a moving disc's velocity is
// estimated; class and colour gate the assignment; tracks end when unseen; and two moving discs
// at 5 km/h crossing each other keep their identities in >= 95 % of 200 seeded crossings
// (detections at about 5 Hz with jitter, 5 cm noise and 20 % missed).
#include "agent/tracking/object_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace aerie::tracking {
namespace {

constexpr std::int8_t kRed = 1, kYellow = 4;

Measurement at(const Eigen::Vector3d& p, std::int8_t colour, bool large = false) {
  Measurement m;
  m.position = p;
  m.colour = colour;
  m.large = large;
  return m;
}

TEST(ObjectTracker, StaticDiscConvergesAndKeepsItsId) {
  ObjectTracker tr;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 0.05);
  const Eigen::Vector3d truth(3, -2, 0);
  int id = 0;
  for (int k = 0; k < 50; ++k) {
    const auto ids =
        tr.update(0.2 * k, {at(truth + Eigen::Vector3d(n(rng), n(rng), n(rng)), kRed)});
    if (k == 0) id = ids[0];
    EXPECT_EQ(ids[0], id);
  }
  ASSERT_EQ(tr.tracks().size(), 1U);
  EXPECT_LT((tr.tracks()[0].position() - truth).norm(), 0.03);
  EXPECT_TRUE(tr.tracks()[0].confirmed());
  EXPECT_FALSE(tr.tracks()[0].moving);
}

TEST(ObjectTracker, MovingDiscVelocityIsEstimated) {
  ObjectTracker tr;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0, 0.05);
  std::uniform_real_distribution<double> jitter(0.15, 0.3);
  const Eigen::Vector3d v(1.0, -0.8, 0);
  double t = 0;
  for (int k = 0; k < 60; ++k, t += jitter(rng))
    tr.update(t, {at(v * t + Eigen::Vector3d(n(rng), n(rng), 0), kYellow)});
  ASSERT_EQ(tr.tracks().size(), 1U);
  EXPECT_TRUE(tr.tracks()[0].moving);
  EXPECT_LT((tr.tracks()[0].velocity() - v.head<2>()).norm(), 0.15);
}

TEST(ObjectTracker, ClassAndColourGateAndUnseenTracksEnd) {
  ObjectTracker tr;
  tr.update(0, {at({0, 0, 0}, kRed)});
  // Same place, another colour and a large object: new tracks, not the red one.
  const auto ids = tr.update(0.2, {at({0.05, 0, 0}, 2), at({0, 0.05, 0}, kRed, true)});
  EXPECT_EQ(tr.tracks().size(), 3U);
  EXPECT_NE(ids[0], ids[1]);
  EXPECT_NE(ids[0], 1);
  EXPECT_NE(ids[1], 1);
  // Beyond the gate: a new track.
  EXPECT_NE(tr.update(0.4, {at({2, 0, 0}, kRed)})[0], 1);
  tr.update(10, {});
  EXPECT_TRUE(tr.tracks().empty());
  EXPECT_THROW(tr.update(5, {}), std::invalid_argument);
}

TEST(ObjectTracker, CrossingMovingDiscsKeepTheirIdentities) {
  constexpr int kCrossings = 200;
  const double speed = 5 / 3.6;  // [m/s]
  int clean = 0;
  for (int c = 0; c < kCrossings; ++c) {
    std::mt19937_64 rng(1000 + c);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> noise(0, 0.05);
    // Two discs on straight lines through the origin at 20-160 deg to each other, the second
    // reaching the crossing point with an offset of 0.25-0.6 m along its path (discs are 0.2 m
    // across and cannot pass through each other).
    const double a0 = 2 * M_PI * u(rng);
    const double a1 = a0 + (u(rng) < 0.5 ? 1 : -1) * (20 + 140 * u(rng)) * M_PI / 180;
    const double s0 = speed * (0.6 + 0.4 * u(rng)), s1 = speed * (0.6 + 0.4 * u(rng));
    const Eigen::Vector3d d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    const double lag = (u(rng) < 0.5 ? 1 : -1) * (0.25 + 0.35 * u(rng));
    auto pos = [&](int i, double t) {
      return i == 0 ? Eigen::Vector3d(d0 * s0 * (t - 5))
                    : Eigen::Vector3d(d1 * (s1 * (t - 5) + lag));
    };
    ObjectTracker tr;
    int id[2] = {0, 0};
    bool swapped = false;
    double t = 0;
    for (int k = 0; t < 10; ++k, t += 0.15 + 0.1 * u(rng)) {
      std::vector<Measurement> m;
      std::vector<int> who;
      for (int i = 0; i < 2; ++i) {
        if (k > 1 && u(rng) < 0.2) continue;  // missed
        m.push_back(at(pos(i, t) + Eigen::Vector3d(noise(rng), noise(rng), 0), kYellow));
        who.push_back(i);
      }
      const std::vector<int> ids = tr.update(t, m);
      for (std::size_t j = 0; j < ids.size(); ++j) {
        int& mine = id[who[j]];
        if (mine == 0) mine = ids[j];
        if (ids[j] != mine) swapped = true;
      }
    }
    if (!swapped) ++clean;
  }
  std::printf("  %d of %d crossings without an identity swap\n", clean, kCrossings);
  EXPECT_GE(clean, kCrossings * 95 / 100);
}

}  // namespace
}  // namespace aerie::tracking
