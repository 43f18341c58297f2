// Re-planning after a loss: when the FleetRegistry declares a fleet MAV LOST while its last
// status said EXPLORE and re-planning is enabled, the swaths flown so far are estimated from each
// MAV's reported waypoint_index (plus the missions it flew before), coverage::replan_remaining
// shares what is left among the MAVs still UP from where their odometry (else their reported
// progress) puts them, and MissionDistribution sends them new missions. Every decision, including
// the reason nothing is re-planned, goes to the EventLog. A position more than kStartMargin
// outside the arena's bounding box (or not finite) is refused as a start, and said so: the agent
// starts from its reported progress instead; the planner refuses (logged) what it cannot plan.
#pragma once

#include <string>

#include "groundstation/event_log.hpp"
#include "groundstation/fleet_registry.hpp"
#include "groundstation/mission_distribution.hpp"
#include "protocol/executor.hpp"

namespace aerie {

class Replanner {
 public:
  // @pre every reference outlives the replanner.
  Replanner(Executor& executor, FleetRegistry& registry, MissionDistribution& missions,
            EventLog& log, bool enabled);
  Replanner(const Replanner&) = delete;
  Replanner& operator=(const Replanner&) = delete;

  // Turns re-planning on or off (logged when it changes).
  void set_enabled(bool enabled);
  bool enabled() const { return enabled_; }
  // Re-plans done so far.
  int replans() const { return replans_; }

  // [m] how far outside the arena's bounding box a live agent's odometry may put its start.
  static constexpr double kStartMargin = 50;

 private:
  // Why `p` [m] [enu] cannot be a re-plan start; empty when it can.
  std::string unusable_start(const coverage::Point& p) const;
  void on_lost(int id);
  void replan_after_loss(int lost_id);
  void log(EventLevel level, int agent, std::string text);

  Executor& executor_;
  const FleetRegistry& registry_;
  MissionDistribution& missions_;
  EventLog& log_;
  bool enabled_;
  int replans_ = 0;
};

}  // namespace aerie
