// The scorer on a bus sees what was published on the truth, status, odometry, world-event and
// object-report channels, and scores it as a MissionScorer fed the same messages by hand.
#include "sil/bus_scorer.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "coverage/free_area.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"

namespace aerie::sil {
namespace {

using S = aerie_msgs::mission_state_t;
using K = aerie_msgs::sim_event_kind_t;

coverage::Arena square(double side) {
  coverage::Arena a;
  a.boundary.outer = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  return a;
}

aerie_msgs::sim_ground_truth_t truth(std::int64_t utime, double x) {
  aerie_msgs::sim_ground_truth_t t{};
  t.header.utime = utime;
  aerie_msgs::body_state_t b{};
  b.id = 1;
  b.kind = aerie_msgs::body_state_t::KIND_MAV;
  b.position.x = x;
  b.position.y = 5;
  b.position.z = 4;
  b.orientation[0] = 1;
  t.bodies.push_back(b);
  t.num_bodies = 1;
  return t;
}

aerie_msgs::agent_status_t status(std::int64_t utime, std::int8_t state) {
  aerie_msgs::agent_status_t s{};
  s.header.utime = utime;
  s.agent_id = 1;
  s.mission_state.value = state;
  s.rtk_fix.value = aerie_msgs::rtk_fix_t::FIXED;
  return s;
}

aerie_msgs::odometry_t odometry(std::int64_t utime, double x) {
  aerie_msgs::odometry_t o{};
  o.header.utime = utime;
  o.agent_id = 1;
  o.position.x = x + 0.2;
  o.position.y = 5;
  o.position.z = 4;
  o.orientation[0] = 1;
  return o;
}

TEST(BusScorer, ScoresWhatCrossesTheBusAsTheScorerFedByHand) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  coverage::PlanParams params;
  params.fov_deg = 60;
  params.aspect = 0.5;
  PointsTable points;
  points.set(aerie_msgs::object_color_t::BLUE, 7);
  const BusScorer on_bus(bus, square(20), params, points, BoxAirspace{});
  ScoreOptions so;
  so.points = points;
  so.dropbox = BoxAirspace{};
  so.fov_deg = 60;
  so.aspect = 0.5;
  MissionScorer by_hand(coverage::compute_free_area(square(20)), so);

  auto send = [&](std::string_view channel, const auto& msg) { bus.publish(channel, encode(msg)); };
  std::int64_t t = 1'000'000;
  by_hand.status(status(t, S::EXPLORE));
  send(channels::kAgentStatus, status(t, S::EXPLORE));
  for (double x = 0; x <= 20; x += 0.5, t += 100'000) {
    by_hand.truth(truth(t, x));
    send(channels::kSimGroundTruth, truth(t, x));
    by_hand.odometry(odometry(t - 50'000, x));
    send(channels::kOdometry, odometry(t - 50'000, x));
  }
  // The trial: a detection (reported twice), an attempt, a pick, a delivery of a blue disc.
  aerie_msgs::object_report_t report{};
  report.agent_id = 1;
  report.track_id = 4;
  report.event = aerie_msgs::object_report_t::DETECTED;
  for (int i = 0; i < 2; ++i) {
    by_hand.object_report(report);
    send(channels::kObjectReport, report);
  }
  report.event = aerie_msgs::object_report_t::PICKUP_ATTEMPT;
  by_hand.object_report(report);
  send(channels::kObjectReport, report);
  int count = 0;
  for (auto [kind, detail] : {std::pair<std::int8_t, std::string>{K::PICKUP, "hold 15 N"},
                              {K::LANDED_OBJECT, "in_box blue"}}) {
    aerie_msgs::sim_event_t e{};
    e.kind.value = kind;
    e.body = 1;
    e.other = 101;
    e.detail = detail;
    e.kind_count = 1;
    e.header.seq = ++count;
    by_hand.event(e);
    send(channels::kSimEvent, e);
  }
  by_hand.status(status(t, S::LANDED));
  send(channels::kAgentStatus, status(t, S::LANDED));
  // Bytes that do not decode are dropped, not scored.
  const std::uint8_t junk[3] = {1, 2, 3};
  bus.publish(channels::kAgentStatus, junk);
  ex.run_for(std::chrono::seconds(1));

  const MissionScore got = on_bus.score(), want = by_hand.score();
  EXPECT_GT(want.coverage_ratio, 0.1);
  EXPECT_DOUBLE_EQ(got.coverage_ratio, want.coverage_ratio);
  EXPECT_DOUBLE_EQ(got.exploration_makespan_s, want.exploration_makespan_s);
  ASSERT_EQ(got.agents.size(), 1u);
  EXPECT_EQ(got.agents[0].final_state, "LANDED");
  EXPECT_DOUBLE_EQ(got.agents[0].distance_m, want.agents[0].distance_m);
  EXPECT_DOUBLE_EQ(got.agents[0].position_rmse_m, want.agents[0].position_rmse_m);
  EXPECT_EQ(got.agents[0].odometry_samples, want.agents[0].odometry_samples);
  EXPECT_EQ(got.detections, 1);
  EXPECT_EQ(got.pick_attempts, 1);
  EXPECT_EQ(got.picks, 1);
  EXPECT_EQ(got.touches, 1);
  EXPECT_EQ(got.discs_delivered, 1);
  EXPECT_EQ(got.discs_in_box, 1);
  EXPECT_EQ(got.points, 7);
  EXPECT_EQ(got.agents[0].delivered, want.agents[0].delivered);
  EXPECT_EQ(got.agents[0].points, 7);
  EXPECT_EQ(got.agents[0].picks, 1);
  EXPECT_EQ(got.agents[0].pick_attempts, 1);
}

}  // namespace
}  // namespace aerie::sil
