// The mission scorer on synthetic message streams whose answers are known by construction.
#include "sil/mission_score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"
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

namespace aerie::sil {
namespace {

aerie_msgs::sim_event_t world_event(std::int8_t kind, int body, int kind_count,
                                    std::string detail = "") {
  aerie_msgs::sim_event_t e{};
  e.kind.value = kind;
  e.body = body;
  e.other = 101;
  e.kind_count = kind_count;
  e.detail = std::move(detail);
  return e;
}

aerie_msgs::object_report_t report(int agent, int track, std::int8_t event) {
  aerie_msgs::object_report_t r{};
  r.agent_id = agent;
  r.track_id = track;
  r.event = event;
  return r;
}

TEST(MissionScorer, TrialFiguresFromWorldEventsAndObjectReports) {
  using K = aerie_msgs::sim_event_kind_t;
  using R = aerie_msgs::object_report_t;
  MissionScorer s(square(10));
  // Agent 1: three tracks detected (one reported twice), two attempts, two touches, one pick,
  // delivered a green disc in the box. Agent 2: one detection, one attempt, a pick, lost in
  // flight, then picked again and dropped a yellow disc in the zone.
  for (auto [agent, track, event] : {std::tuple{1, 1, R::DETECTED},
                                     {1, 2, R::DETECTED},
                                     {1, 2, R::DETECTED},
                                     {1, 3, R::DETECTED},
                                     {1, 1, R::PICKUP_ATTEMPT},
                                     {1, 2, R::PICKUP_ATTEMPT},
                                     {2, 1, R::DETECTED},
                                     {2, 1, R::PICKUP_ATTEMPT},
                                     {2, 1, R::DELIVERED}})
    s.object_report(report(agent, track, event));
  s.event(world_event(K::PICKUP_FAILED, 1, 1, "offset 0.080 m > 0.070 m"));
  s.event(world_event(K::PICKUP, 1, 1, "hold 15 N"));
  s.event(world_event(K::PICKUP, 2, 2, "hold 12 N"));
  s.event(world_event(K::LOST, 2, 1, "overload"));
  s.event(world_event(K::LANDED_OBJECT, 1, 1, "in_box green"));
  s.event(world_event(K::LANDED_OBJECT, 1, 2, "outside red"));
  // The world's third PICKUP never arrived; the fourth's kind_count says there were four.
  s.event(world_event(K::PICKUP, 2, 4, "hold 12 N"));
  s.event(world_event(K::LANDED_OBJECT, 2, 3, "dropping_zone yellow"));
  const MissionScore m = s.score();
  EXPECT_EQ(m.detections, 4);
  EXPECT_EQ(m.pick_attempts, 3);
  EXPECT_EQ(m.picks, 4);  // the world's count (kind_count 4): one of them was not received
  EXPECT_EQ(m.touches, 5);
  EXPECT_EQ(m.discs_lost, 1);
  EXPECT_EQ(m.discs_delivered, 2);
  EXPECT_EQ(m.discs_in_box, 1);
  EXPECT_EQ(m.discs_in_zone, 1);
  EXPECT_EQ(m.points, 2 + 4);          // green 2, yellow 4
  EXPECT_EQ(m.dropbox_violations, 0);  // no airspace given
  ASSERT_EQ(m.agents.size(), 2u);
  const AgentScore &a = m.agents[0], &b = m.agents[1];
  EXPECT_EQ(a.id, 1);
  EXPECT_EQ(a.detections, 3);
  EXPECT_EQ(a.pick_attempts, 2);
  EXPECT_EQ(a.touches, 2);
  EXPECT_EQ(a.picks, 1);
  EXPECT_EQ(a.delivered, 1);
  EXPECT_EQ(a.points, 2);
  EXPECT_EQ(b.detections, 1);
  EXPECT_EQ(b.pick_attempts, 1);
  EXPECT_EQ(b.picks, 2);  // received
  EXPECT_EQ(b.lost, 1);
  EXPECT_EQ(b.delivered, 1);
  EXPECT_EQ(b.points, 4);
}

TEST(MissionScorer, DropboxViolationsArePairsEnteringTheBoxAirspaceTogether) {
  ScoreOptions o;
  o.dropbox = BoxAirspace{{0, 0}, 1.5, 4.0};
  MissionScorer s(square(10), o);
  std::int64_t t = 0;
  const auto at = [&](Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c) {
    s.truth(truth(t += 20'000, {{1, a}, {2, b}, {3, c}}));
  };
  const Eigen::Vector3d away(20, 0, 5), box(0.5, 0.5, 2), high(0, 0, 6), edge(1.4, -1.4, 3.9);
  at(box, away, high);  // one inside; one above it (transit at altitude)
  at(box, away, high);
  EXPECT_EQ(s.score().dropbox_violations, 0);
  at(box, edge, high);  // 2 joins 1
  at(box, edge, high);  // still the same occasion
  EXPECT_EQ(s.score().dropbox_violations, 1);
  at(box, edge, edge);  // 3 joins both: two more pairs
  EXPECT_EQ(s.score().dropbox_violations, 3);
  at(box, away, away);
  at(box, edge, away);  // 2 again
  EXPECT_EQ(s.score().dropbox_violations, 4);
  EXPECT_FALSE(o.dropbox->contains({1.6, 0, 1}));
  EXPECT_FALSE(o.dropbox->contains({0, 0, 4.1}));
}

}  // namespace
}  // namespace aerie::sil
