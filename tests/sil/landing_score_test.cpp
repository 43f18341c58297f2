// The Challenge 1 scorer on synthetic world events and ground truth with known answers.
#include "sil/landing_score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"

namespace aerie::sil {
namespace {

using B = aerie_msgs::body_state_t;
using K = aerie_msgs::sim_event_kind_t;

B body(std::int8_t kind, int id, Eigen::Vector3d p, Eigen::Vector3d v, double heading = 0) {
  B b{};
  b.id = id;
  b.kind = kind;
  b.position = {p.x(), p.y(), p.z()};
  b.velocity = {v.x(), v.y(), v.z()};
  b.orientation[0] = std::cos(heading / 2);
  b.orientation[3] = std::sin(heading / 2);
  return b;
}

aerie_msgs::sim_ground_truth_t truth(const Eigen::Vector3d& mav, const Eigen::Vector3d& mav_v,
                                     const Eigen::Vector3d& deck, const Eigen::Vector3d& deck_v,
                                     double heading = 0) {
  aerie_msgs::sim_ground_truth_t t{};
  t.bodies = {body(B::KIND_MAV, 1, mav, mav_v), body(B::KIND_PLATFORM, 300, deck, deck_v, heading)};
  t.num_bodies = 2;
  return t;
}

aerie_msgs::sim_event_t event(double t_s, std::int8_t kind, double value = 0,
                              std::string detail = "") {
  aerie_msgs::sim_event_t e{};
  e.t_s = t_s;
  e.kind.value = kind;
  e.body = 1;
  e.value = value;
  e.detail = std::move(detail);
  return e;
}

const Eigen::Vector3d kDeckV(15 / 3.6, 0, 0);

TEST(LandingScorer, ALandingOnTheDeckIsTimedFromArmingToMotorsOff) {
  LandingScorer s;
  s.event(event(2, K::ARMED));
  s.truth(truth({0, -28, 5}, {0, 0, 0}, {10, 0, 1.5}, kDeckV));
  s.event(event(20, K::LANDED, 0.6, "platform"));
  s.truth(truth({10.3, 0.4, 1.85}, kDeckV, {10, 0, 1.5}, kDeckV));
  EXPECT_FALSE(s.score().landed) << "motors still on";
  s.event(event(20.1, K::DISARMED));
  const LandingScore& r = s.score();
  EXPECT_TRUE(r.landed);
  EXPECT_NEAR(*r.landing_time_s, 18.1, 1e-9);
  EXPECT_NEAR(*r.platform_speed_kmh, 15, 1e-9);
  EXPECT_NEAR(*r.touchdown_offset_m, 0.5, 1e-9);
  EXPECT_NEAR(*r.touchdown_rel_speed_mps, 0.6, 1e-12);
  EXPECT_EQ(r.crashes, 0);
  EXPECT_EQ(r.unsafe_descents, 0);
}

TEST(LandingScorer, ACrashOnTheDeckIsNoLanding) {
  LandingScorer s;
  s.event(event(1, K::ARMED));
  s.truth(truth({10, 0, 3}, {0, 0, -1}, {10, 0, 1.5}, kDeckV));
  s.event(event(5, K::CRASH, 4.2, "platform"));
  s.event(event(5, K::DISARMED));
  EXPECT_FALSE(s.score().landed);
  EXPECT_EQ(s.score().crashes, 1);
  EXPECT_NEAR(*s.score().touchdown_rel_speed_mps, 4.2, 1e-12);
}

TEST(LandingScorer, SinkingLowBesideTheDeckIsAnUnsafeDescentOnce) {
  LandingScorer s;
  // Over the deck (turned 45 deg): safe; 2 m beside it: unsafe, counted once per episode.
  s.truth(truth({10.5, 0.5, 2.5}, {0, 0, -0.5}, {10, 0, 1.5}, kDeckV, std::numbers::pi / 4));
  EXPECT_EQ(s.score().unsafe_descents, 0);
  s.truth(truth({12, 0, 2.5}, {0, 0, -0.5}, {10, 0, 1.5}, kDeckV));
  s.truth(truth({12, 0, 2.4}, {0, 0, -0.5}, {10, 0, 1.5}, kDeckV));
  EXPECT_EQ(s.score().unsafe_descents, 1);
  // Climbing there, or sinking above 3 m, or standing on the ground: none.
  s.truth(truth({12, 0, 2.4}, {0, 0, 0.5}, {10, 0, 1.5}, kDeckV));
  s.truth(truth({12, 0, 3.5}, {0, 0, -0.5}, {10, 0, 1.5}, kDeckV));
  s.truth(truth({12, 0, 0.35}, {0, 0, -0.5}, {10, 0, 1.5}, kDeckV));
  EXPECT_EQ(s.score().unsafe_descents, 1);
  s.truth(truth({12, 0, 2.0}, {0, 0, -0.5}, {10, 0, 1.5}, kDeckV));
  EXPECT_EQ(s.score().unsafe_descents, 2);
}

TEST(LandingScorer, ALandingOnTheGroundIsNone) {
  LandingScorer s;
  s.event(event(1, K::ARMED));
  s.event(event(9, K::LANDED, 0.3, "ground"));
  s.event(event(10, K::DISARMED));
  EXPECT_FALSE(s.score().landed);
  EXPECT_FALSE(s.score().touchdown_offset_m);
}

}  // namespace
}  // namespace aerie::sil
