// The ground station's score: the agents' signed object reports (re-sent reports counted once,
// forged or unsigned ones not at all), the simulated drop box's landings, the points
// table, the per-MAV credit, the events it logs (what the flight log records) and what the fleet
// view and the dashboard JSON show of it.
#include "groundstation/trial_score.hpp"

#include <gtest/gtest.h>

#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"
#include "groundstation/fleet_view.hpp"
#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using mission_test::roster;
using C = aerie_msgs::object_color_t;
using R = aerie_msgs::object_report_t;

struct ScoreRig {
  explicit ScoreRig(bool box_sensing) : bus(ex), verifier(roster()) {
    TrialScoreOptions o;
    o.points.set(C::RED, 3);
    o.box_sensing = box_sensing;
    score.emplace(bus, ex, verifier, log, o);
  }
  // Agent `id` reports `event` about its track `track` of colour `colour`, signed as `signer`.
  void report(int id, int track, std::int8_t event, std::int8_t colour, int signer_id) {
    const Signer signer(signer_id, simulation_key(signer_id));
    Publisher<aerie_msgs::object_report_t> pub(bus, ex, std::string(channels::kObjectReport),
                                               signer_id, &signer);
    aerie_msgs::object_report_t r{};
    r.agent_id = id;
    r.track_id = track;
    r.event = event;
    r.color.value = colour;
    r.confidence = 1;
    pub.publish(r);
    ex.run_for(10ms);
  }
  void box(int mav, int object, const std::string& detail) {
    Publisher<aerie_msgs::sim_event_t> pub(bus, ex, std::string(channels::kSimEvent),
                                           aerie_msgs::header_t::SIMULATOR);
    aerie_msgs::sim_event_t e{};
    e.kind.value = aerie_msgs::sim_event_kind_t::LANDED_OBJECT;
    e.body = mav;
    e.other = object;
    e.detail = detail;
    e.kind_count = 1;
    pub.publish(e);
    ex.run_for(10ms);
  }

  LockstepExecutor ex;
  InProcessBus bus;
  Verifier verifier;
  EventLog log;
  std::optional<TrialScore> score;
};

TEST(TrialScore, CountsVerifiedReportsOncePerTrackWithThePointsTable) {
  ScoreRig rig(false);
  rig.ex.run_for(1s);
  rig.report(1, 7, R::DELIVERED, C::RED, 1);
  rig.report(1, 7, R::DELIVERED, C::RED, 1);  // re-sent: once
  rig.report(1, 8, R::DROPPED_IN_ZONE, C::BLUE, 1);
  rig.report(2, 3, R::DELIVERED, C::YELLOW, 2);
  rig.report(2, 4, R::PICKED, C::GREEN, 2);    // not a delivery
  rig.report(3, 9, R::DELIVERED, C::BLUE, 2);  // agent 2 speaking for 3: refused
  rig.box(1, 105, "in_box green");             // no box sensing: ignored
  const TrialScore& s = *rig.score;
  EXPECT_EQ(s.total().delivered, 3);
  EXPECT_EQ(s.total().points, 3 + 4 + 4);
  EXPECT_EQ(s.total().in_box, 2);
  EXPECT_EQ(s.total().in_zone, 1);
  EXPECT_EQ(s.total().by_colour[C::RED], 1);
  EXPECT_EQ(s.sensed().delivered, 0);
  ASSERT_EQ(s.mavs().size(), 2u);
  EXPECT_EQ(s.mavs().at(1).reported.delivered, 2);
  EXPECT_EQ(s.mavs().at(1).reported.points, 7);
  EXPECT_EQ(s.mavs().at(2).reported.points, 4);
  // Each delivery is one event of the ground station's log (the recorder's flight log).
  int delivered_events = 0;
  for (const Event& e : rig.log.events())
    if (e.text.rfind("delivered (reported)", 0) == 0) ++delivered_events;
  EXPECT_EQ(delivered_events, 3);
  EXPECT_NE(rig.log.events().back().text.find("score 11 points, 3 objects"), std::string::npos)
      << rig.log.events().back().text;
}

TEST(TrialScore, TheBoxSensingIsTheScoreInASimulatedRun) {
  ScoreRig rig(true);
  rig.ex.run_for(1s);
  rig.report(1, 7, R::DELIVERED, C::RED, 1);
  rig.report(2, 3, R::DELIVERED, C::YELLOW, 2);  // the box says it landed outside: no event
  rig.box(1, 101, "in_box red");
  rig.box(1, 101, "in_box red");  // the same object again: once
  rig.box(3, 104, "dropping_zone green");
  rig.box(2, 106, "outside yellow");  // landed outside: nothing
  const TrialScore& s = *rig.score;
  EXPECT_EQ(s.total().delivered, 2);
  EXPECT_EQ(s.total().points, 3 + 2);
  EXPECT_EQ(s.reported().delivered, 2);
  EXPECT_EQ(s.of(s.mavs().at(1)).delivered, 1);
  EXPECT_EQ(s.of(s.mavs().at(2)).delivered, 0);
  EXPECT_EQ(s.mavs().at(2).reported.delivered, 1);
  EXPECT_EQ(s.of(s.mavs().at(3)).points, 2);

  // The fleet view carries it, per MAV and in total.
  FleetView view(rig.bus, rig.ex, rig.log, rig.verifier, nullptr, nullptr, &s);
  view.rebuild();
  const auto snap = view.snapshot();
  ASSERT_TRUE(snap->score);
  EXPECT_EQ(snap->score->source, "box");
  EXPECT_EQ(snap->score->delivered, 2);
  EXPECT_EQ(snap->score->points, 5);
  EXPECT_EQ(snap->score->in_zone, 1);
  EXPECT_EQ(snap->score->by_colour.at("red"), 1);
  EXPECT_EQ(snap->score->reported_points, 3 + 4);
}

}  // namespace
}  // namespace aerie
