// The Challenge 3 score as the ground station keeps it: objects delivered and points by colour,
// per MAV, from two sources.
//   reports  the agents' own object_report_t on channels::kObjectReport, signed and verified
//            (protocol/message_policy.hpp: an agent reports only for itself): DELIVERED (into
//            the drop box) and DROPPED_IN_ZONE (into the dropping zone, without the semaphore),
//            each (agent, track, event) counted once however often it is re-sent, with the
//            colour the agent gives;
//   box      the drop box's own sensing, in a simulated run only (`box_sensing`): the
//            simulator's LANDED_OBJECT world events on channels::kSimEvent (sim_event_t) whose
//            detail is "in_box COLOUR" or "dropping_zone COLOUR" (each object once, credited
//            to the last MAV that held it). In the field this is the judges' count.
// The score shown (delivered, points, source) is the box's when box sensing is on, else the
// reports'. Every delivery becomes a ground-station event ("delivered: agent 2 put a green disc
// into the box (2 points); score 5 points, 3 objects"), which the recorder stores in the flight
// log's events. Runs on the executor's thread; not thread-safe (the fleet view copies it).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <tuple>

#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "groundstation/event_log.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/points_table.hpp"
#include "protocol/signing.hpp"

namespace aerie {

struct DeliveryCount {
  int delivered = 0;  // objects
  int points = 0;
  int in_box = 0;                  // of `delivered`, into the drop box
  int in_zone = 0;                 // into the dropping zone
  std::array<int, 6> by_colour{};  // delivered, indexed by object_color_t value
  void add(std::int8_t colour, bool box, int pts);
};

struct MavScore {
  DeliveryCount reported;  // from its object reports
  DeliveryCount sensed;    // from the box's sensing (simulated runs)
};

struct TrialScoreOptions {
  PointsTable points;
  bool box_sensing = false;  // also count the simulator's box landings (LANDED_OBJECT)
};

class TrialScore {
 public:
  // Subscribes at once (object reports verified by `verifier`; world events when box_sensing).
  // @pre bus, executor, verifier and log outlive the score.
  TrialScore(Bus& bus, Executor& executor, Verifier& verifier, EventLog& log,
             TrialScoreOptions options);
  TrialScore(const TrialScore&) = delete;
  TrialScore& operator=(const TrialScore&) = delete;

  // What an accepted report or event does (the subscriptions call these).
  void report(const aerie_msgs::object_report_t& msg);
  void box_event(const aerie_msgs::sim_event_t& msg);

  const std::map<int, MavScore>& mavs() const { return mavs_; }
  const DeliveryCount& reported() const { return reported_; }
  const DeliveryCount& sensed() const { return sensed_; }
  bool box_sensing() const { return options_.box_sensing; }
  // The score shown: the box's with box sensing, else the reports'.
  const DeliveryCount& total() const { return options_.box_sensing ? sensed_ : reported_; }
  const DeliveryCount& of(const MavScore& m) const {
    return options_.box_sensing ? m.sensed : m.reported;
  }
  const PointsTable& points() const { return options_.points; }

 private:
  void announce(int agent, std::int8_t colour, bool box, int pts, const char* source);

  Executor& executor_;
  EventLog& log_;
  TrialScoreOptions options_;
  std::map<int, MavScore> mavs_;
  DeliveryCount reported_, sensed_;
  std::set<std::tuple<int, int, int>> seen_reports_;  // (agent, track, event)
  std::set<int> seen_objects_;                        // object ids the box counted
  Subscription reports_sub_, events_sub_;
};

}  // namespace aerie
