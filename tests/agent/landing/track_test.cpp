// The figure-eight track as a piecewise cubic spline: its cached lookups agree with the exact
// spline and with the simulator's closed-form track, the nearest-point grid with a brute-force
// search, and a pose moves it.
#include "agent/landing/track.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/world.hpp"

namespace aerie::landing {
namespace {

TEST(Track, MatchesTheSimulatorsFigureEight) {
  const Track track = Track::figure_eight({});
  const sim::FigureEight truth(20, 55);
  EXPECT_NEAR(track.length(), truth.length(), 0.02);
  for (double s = 0; s < truth.length(); s += 0.37) {
    const Eigen::Vector2d p = track.point(s);
    EXPECT_LT(truth.distance_to(p), 0.005) << "s " << s;
    EXPECT_LT((p - truth.point(s)).norm(), 0.02) << "s " << s;
    Eigen::Vector2d t;
    truth.point(s, &t);
    EXPECT_GT(track.tangent(s).dot(t), 0.9999) << "s " << s;
  }
}

TEST(Track, ParameterAndArcLengthInvertEachOther) {
  const Track track = Track::figure_eight({});
  for (double p = 0; p < 1; p += 0.013) {
    const double s = track.arc_length_at(p);
    EXPECT_NEAR(track.parameter_at(s), p, 1e-6);
    EXPECT_LT((track.point(s) - track.spline_point(p)).norm(), 1e-3);
  }
}

TEST(Track, NearestPointAgreesWithBruteForce) {
  const Track track = Track::figure_eight({});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> along(0, track.length()), across(-4, 4);
  for (int i = 0; i < 2000; ++i) {
    const double s = along(rng), d = across(rng);
    const Eigen::Vector2d q = track.position(s, d);
    const auto n = track.nearest(q);
    ASSERT_TRUE(n.has_value());
    // Brute force over the chords between the samples.
    double best = 1e9;
    const auto& v = track.samples();
    for (std::size_t k = 0; k + 1 < v.size(); ++k) {
      const Eigen::Vector2d ab = v[k + 1] - v[k];
      const double f = std::clamp((q - v[k]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (v[k] + f * ab - q).norm());
    }
    EXPECT_NEAR(std::abs(n->offset), best, 0.01) << "s " << s << " d " << d;
    EXPECT_LT((track.position(n->s, n->offset) - q).norm(), 0.01);
  }
  EXPECT_FALSE(track.nearest({0, 40}).has_value());  // beyond the band
}

TEST(Track, APoseMovesAndTurnsIt) {
  TrackShape shape;
  shape.centre_m = {10, -5};
  shape.heading_deg = 90;
  const Track moved = Track::figure_eight(shape);
  const Track home = Track::figure_eight({});
  for (double s = 0; s < home.length(); s += 5) {
    const Eigen::Vector2d p = home.point(s);
    EXPECT_LT((moved.point(s) - (Eigen::Vector2d(-p.y(), p.x()) + shape.centre_m)).norm(), 1e-6);
  }
  EXPECT_THROW(Track::figure_eight({.radius_m = 20, .centre_distance_m = 30}),
               std::invalid_argument);
}

}  // namespace
}  // namespace aerie::landing
