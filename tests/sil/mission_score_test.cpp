// The mission scorer on synthetic message streams whose answers are known by construction.
#include "sil/mission_score.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "coverage/arena.hpp"

namespace aerie::sil {
namespace {

using S = aerie_msgs::mission_state_t;

coverage::FreeArea square(double side) {
  coverage::Arena a;
  a.boundary.outer = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  return coverage::compute_free_area(a);
}

aerie_msgs::sim_ground_truth_t truth(std::int64_t utime,
                                     const std::vector<std::pair<int, Eigen::Vector3d>>& mavs) {
  aerie_msgs::sim_ground_truth_t t{};
  t.header.utime = utime;
  for (const auto& [id, p] : mavs) {
    aerie_msgs::body_state_t b{};
    b.id = id;
    b.kind = aerie_msgs::body_state_t::KIND_MAV;
    b.position.x = p.x();
    b.position.y = p.y();
    b.position.z = p.z();
    b.orientation[0] = 1;
    t.bodies.push_back(b);
  }
  t.num_bodies = static_cast<std::int32_t>(t.bodies.size());
  return t;
}

aerie_msgs::agent_status_t status(std::int64_t utime, int id, std::int8_t state,
                                  std::int8_t fix = aerie_msgs::rtk_fix_t::FIXED) {
  aerie_msgs::agent_status_t s{};
  s.header.utime = utime;
  s.agent_id = id;
  s.mission_state.value = state;
  s.rtk_fix.value = fix;
  return s;
}

TEST(MissionScorer, LawnmowerOverASquareCoversItAndSeparationDistanceRmseAreExact) {
  // 20 m square; at h = 5 m and fov 90 deg the footprint is 10 m wide, 7.5 m long: two sweeps
  // along x at y = 5 and y = 15, each from x = 0 to 20, cover the whole square.
  MissionScorer scorer(square(20));
  std::vector<Eigen::Vector3d> path;
  for (double x = 0; x <= 20.0001; x += 0.1) path.emplace_back(x, 5, 5);
  for (double y = 5; y <= 15.0001; y += 0.1) path.emplace_back(20, y, 5);
  for (double x = 20; x >= -0.0001; x -= 0.1) path.emplace_back(x, 15, 5);
  std::int64_t t = 1'000'000;
  scorer.status(status(t, 1, S::EXPLORE));
  double length = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) length += (path[i] - path[i - 1]).norm();
    // A second MAV hovering 3 m above the first point's row, at (10, -3, 5): closest 8 m away.
    scorer.truth(truth(t, {{1, path[i]}, {2, {10, -3, 5}}}));
    if (i % 10 == 5) {
      aerie_msgs::odometry_t o{};
      o.header.utime = t - 10'000;  // between two truth samples: truth is interpolated
      o.agent_id = 1;
      const Eigen::Vector3d p = 0.5 * (path[i] + path[i - 1]) + Eigen::Vector3d(0.3, 0, 0.4);
      o.position.x = p.x();
      o.position.y = p.y();
      o.position.z = p.z();
      scorer.odometry(o);
    }
    t += 20'000;
    if (i == path.size() / 2) scorer.status(status(t, 1, S::EXPLORE, aerie_msgs::rtk_fix_t::FLOAT));
  }
  scorer.status(status(t, 1, S::LAND));
  scorer.status(status(t + 1'000'000, 1, S::LANDED));
  const MissionScore s = scorer.score();
  EXPECT_GT(s.coverage_ratio, 0.999);
  EXPECT_NEAR(s.min_separation_m, 8.0, 1e-9);
  EXPECT_NEAR(s.exploration_makespan_s, static_cast<double>(t - 1'000'000) * 1e-6, 1e-9);
  ASSERT_EQ(s.agents.size(), 2u);
  EXPECT_EQ(s.agents[0].id, 1);
  EXPECT_NEAR(s.agents[0].distance_m, length, 1e-6);
  EXPECT_EQ(s.agents[0].final_state, "LANDED");
  EXPECT_NEAR(s.agents[0].position_rmse_m, 0.5, 1e-9);
  EXPECT_GT(s.agents[0].odometry_samples, 40);
  // Reports while airborne: EXPLORE (FIXED), EXPLORE (FLOAT), LAND (FIXED).
  EXPECT_NEAR(s.agents[0].rtk_fix_fraction, 2.0 / 3.0, 1e-9);
  EXPECT_EQ(s.agents[1].final_state, "UNKNOWN");
}

TEST(MissionScorer, OnlyExploringFlightCountsForCoverage) {
  MissionScorer scorer(square(20));
  std::int64_t t = 0;
  scorer.status(status(t, 1, S::TAKEOFF));
  for (double x = 0; x <= 20; x += 0.5, t += 100'000) scorer.truth(truth(t, {{1, {x, 5, 5}}}));
  EXPECT_EQ(scorer.score().coverage_ratio, 0.0);
  scorer.status(status(t, 1, S::EXPLORE));
  for (double x = 20; x >= 0; x -= 0.5, t += 100'000) scorer.truth(truth(t, {{1, {x, 5, 5}}}));
  // One 10 m wide sweep along y = 5 over x in [0, 20] (lengthened by 3.75 m at each end, cut
  // by the square): half of the square.
  EXPECT_NEAR(scorer.score().coverage_ratio, 0.5, 1e-6);
}

}  // namespace
}  // namespace aerie::sil
