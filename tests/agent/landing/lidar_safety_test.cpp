// The descent's lidar safety check: the beam's contact point, and the two Mahalanobis tests on
// a MAV over the deck, beside it, tilted, and with the beam on the ground instead of the deck.
#include "agent/landing/lidar_safety.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie::landing {
namespace {

constexpr double kDeck = 1.5;

SafetyInput over_deck(double height, const Eigen::Vector2d& offset) {
  SafetyInput in;
  in.mav_position = {10 + offset.x(), -4 + offset.y(), kDeck + height};
  in.mav_covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
  in.range_m = height;
  in.range_valid = true;
  in.deck_position = {10, -4};
  in.deck_covariance = Eigen::Matrix2d::Identity() * 0.05 * 0.05;
  in.deck_z_m = kDeck;
  return in;
}

TEST(LidarSafety, ContactPointFollowsTheAttitude) {
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d c = beam_contact({1, 2, 5}, roll, 2);
  // Rolled right by 0.3 rad about x: body -z points to +y.
  EXPECT_NEAR(c.x(), 1, 1e-12);
  EXPECT_NEAR(c.y(), 2 + 2 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(c.z(), 5 - 2 * std::cos(0.3), 1e-12);
}

TEST(LidarSafety, CentredOverTheDeckIsSafe) {
  const LidarSafety check;
  const SafetyResult r = check.check(over_deck(1.5, {0.1, -0.1}));
  EXPECT_TRUE(r.safe());
  EXPECT_LT(r.over_deck_distance, 0.5);
  EXPECT_LT(r.beam_distance, 0.5);
  EXPECT_NEAR(r.contact.z(), kDeck, 1e-9);
}

TEST(LidarSafety, BesideTheDeckFailsTheTwoDimensionalTest) {
  const LidarSafety check;
  // 0.6 m off the centre: the deck's half side is 0.75 m, but the test wants the MAV well inside.
  const SafetyResult r = check.check(over_deck(1.5, {0.6, 0}));
  EXPECT_FALSE(r.over_deck);
  EXPECT_FALSE(r.safe());
}

TEST(LidarSafety, BeamOnTheGroundFailsTheThreeDimensionalTest) {
  const LidarSafety check;
  SafetyInput in = over_deck(1.5, {0.1, 0});
  in.range_m = 1.5 + kDeck;  // the beam passed the deck: it measured the ground
  const SafetyResult r = check.check(in);
  EXPECT_TRUE(r.over_deck);
  EXPECT_FALSE(r.beam_on_deck);
  EXPECT_NEAR(r.contact.z(), 0, 1e-9);
  in.range_valid = false;
  EXPECT_FALSE(check.check(in).beam_on_deck);
  EXPECT_TRUE(std::isinf(check.check(in).beam_distance));
}

TEST(LidarSafety, ATiltPutsTheContactBesideTheDeck) {
  const LidarSafety check;
  SafetyInput in = over_deck(2.0, {0, 0});
  in.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  in.range_m = 2.0 / std::cos(0.5);
  // The beam meets the deck plane 1.09 m from the centre: off the deck.
  const SafetyResult r = check.check(in);
  EXPECT_TRUE(r.over_deck);
  EXPECT_FALSE(r.beam_on_deck);
}

TEST(LidarSafety, RefusesBadConfigurations) {
  SafetyConfig c;
  c.beam_threshold = 0;
  EXPECT_THROW(LidarSafety{c}, std::invalid_argument);
  c = {};
  c.deck_half_size_m = -1;
  EXPECT_THROW(LidarSafety{c}, std::invalid_argument);
}

}  // namespace
}  // namespace aerie::landing
