// What the security tests see of a fleet on the bus: the genuine messages (those the attacker
// did not forge, see attacker.hpp) the outcome of an attack is judged by: each agent's status
// stream, missions, acks, the ground station's commands, the simulator's clock and ground truth,
// and how far each MAV strayed from its mission's path while exploring.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/operator_reply_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/bus.hpp"

namespace aerie::test::security {

class FleetWatch {
 public:
  // @pre bus outlives the watch.
  explicit FleetWatch(Bus& bus);
  FleetWatch(const FleetWatch&) = delete;
  FleetWatch& operator=(const FleetWatch&) = delete;

  // Genuine agent_status_t by agent id, in arrival order.
  std::map<int, std::vector<aerie_msgs::agent_status_t>> status;
  // The newest genuine mission of each agent, and every mission id each agent was sent.
  std::map<int, aerie_msgs::mission_t> mission;
  std::map<int, std::set<std::int64_t>> mission_ids;
  // Genuine acks, and command_t on the command channel from the ground station.
  std::vector<aerie_msgs::ack_t> acks;
  std::vector<aerie_msgs::command_t> gs_commands;
  std::vector<aerie_msgs::operator_reply_t> operator_replies;
  // The first genuine RTCM message seen.
  std::optional<aerie_msgs::rtcm_t> rtcm;
  // Newest genuine sim_clock_t.sim_utime (0 before any); `ignore_clock` is excluded (the
  // attacker's own forged time).
  std::int64_t sim_utime = 0;
  std::int64_t ignore_clock = -1;
  // Newest header.utime of genuine agent status and heartbeats of any node [us].
  std::int64_t newest_node_stamp = 0;
  // Largest horizontal distance [m] of each MAV's true position from the polyline of its
  // current mission's waypoints, over the ground-truth samples taken while its newest status
  // said EXPLORE and its waypoint index was at least 1 (on the path, past the climb to it), on
  // the first pass over the region (later passes report the index as the count: they fly the
  // path backwards and meet the neighbours where the plan did not time them).
  std::map<int, double> max_path_deviation_m;

  // The newest genuine status of `agent`, nullptr before any.
  const aerie_msgs::agent_status_t* latest(int agent) const;
  // Whether every agent 1..n has a genuine status in `state`.
  bool all_in(int n, std::int8_t state) const;
  // Whether agent `agent` ever reported `state`.
  bool ever_in(int agent, std::int8_t state) const;
  // The first genuine ack (of any agent) for command or mission `ref_id`, nullptr if none.
  const aerie_msgs::ack_t* ack_for(std::int64_t ref_id) const;

 private:
  std::vector<Subscription> subs_;
};

// Horizontal distance [m] of `p` from the polyline through `waypoints` (a single point when there
// is one waypoint). @pre waypoints not empty.
double distance_to_path(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& waypoints);

}  // namespace aerie::test::security
