#include "tests/security/fleet_watch.hpp"

#include <algorithm>
#include <limits>

#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/sim_clock_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_io.hpp"
#include "tests/security/attacker.hpp"

namespace aerie::test::security {

double distance_to_path(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& waypoints) {
  if (waypoints.size() == 1) return (p - waypoints.front()).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Eigen::Vector2d a = waypoints[i], ab = waypoints[i + 1] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

FleetWatch::FleetWatch(Bus& bus) {
  using namespace aerie_msgs;
  subs_.push_back(subscribe<agent_status_t>(
      bus, std::string(channels::kAgentStatus), [this](const agent_status_t& m, std::string_view) {
        if (forged(m.header.seq) || m.header.sender != m.agent_id) return;
        status[m.agent_id].push_back(m);
        newest_node_stamp = std::max(newest_node_stamp, m.header.utime);
      }));
  subs_.push_back(subscribe<heartbeat_t>(
      bus, std::string(channels::kHeartbeat), [this](const heartbeat_t& m, std::string_view) {
        if (!forged(m.header.seq)) newest_node_stamp = std::max(newest_node_stamp, m.header.utime);
      }));
  subs_.push_back(subscribe<mission_t>(bus, std::string(channels::kMissionPrefix) + ".*",
                                       [this](const mission_t& m, std::string_view) {
                                         if (forged(m.header.seq)) return;
                                         mission[m.agent_id] = m;
                                         mission_ids[m.agent_id].insert(m.mission_id);
                                       }));
  subs_.push_back(
      subscribe<ack_t>(bus, std::string(channels::kAck), [this](const ack_t& m, std::string_view) {
        if (!forged(m.header.seq)) acks.push_back(m);
      }));
  subs_.push_back(subscribe<command_t>(
      bus, std::string(channels::kCommand), [this](const command_t& m, std::string_view) {
        if (!forged(m.header.seq) && m.header.sender == header_t::GROUND_STATION)
          gs_commands.push_back(m);
      }));
  subs_.push_back(subscribe<operator_reply_t>(bus, std::string(channels::kOperatorReply),
                                              [this](const operator_reply_t& m, std::string_view) {
                                                if (!forged(m.header.seq))
                                                  operator_replies.push_back(m);
                                              }));
  subs_.push_back(subscribe<rtcm_t>(bus, std::string(channels::kRtcm),
                                    [this](const rtcm_t& m, std::string_view) {
                                      if (!rtcm && !forged(m.header.seq) && m.length > 0) rtcm = m;
                                    }));
  subs_.push_back(subscribe<sim_clock_t>(bus, std::string(channels::kSimClock),
                                         [this](const sim_clock_t& m, std::string_view) {
                                           if (!forged(m.header.seq) && m.sim_utime != ignore_clock)
                                             sim_utime = std::max(sim_utime, m.sim_utime);
                                         }));
  subs_.push_back(subscribe<sim_ground_truth_t>(
      bus, std::string(channels::kSimGroundTruth),
      [this](const sim_ground_truth_t& m, std::string_view) {
        for (const body_state_t& b : m.bodies) {
          if (b.kind != body_state_t::KIND_MAV) continue;
          const agent_status_t* s = latest(b.id);
          auto mi = mission.find(b.id);
          if (s == nullptr || mi == mission.end() || mi->second.waypoints.empty() ||
              s->mission_state.value != mission_state_t::EXPLORE || s->waypoint_index < 1 ||
              s->waypoint_index >= s->waypoint_count)  // later passes report index = count
            continue;
          std::vector<Eigen::Vector2d> path;
          for (const waypoint_t& w : mi->second.waypoints)
            path.emplace_back(w.position.x, w.position.y);
          const double d = distance_to_path({b.position.x, b.position.y}, path);
          double& worst = max_path_deviation_m[b.id];
          worst = std::max(worst, d);
        }
      }));
}

const aerie_msgs::agent_status_t* FleetWatch::latest(int agent) const {
  auto it = status.find(agent);
  return it == status.end() || it->second.empty() ? nullptr : &it->second.back();
}

bool FleetWatch::all_in(int n, std::int8_t state) const {
  for (int id = 1; id <= n; ++id) {
    const aerie_msgs::agent_status_t* s = latest(id);
    if (s == nullptr || s->mission_state.value != state) return false;
  }
  return true;
}

bool FleetWatch::ever_in(int agent, std::int8_t state) const {
  auto it = status.find(agent);
  if (it == status.end()) return false;
  return std::any_of(
      it->second.begin(), it->second.end(),
      [&](const aerie_msgs::agent_status_t& s) { return s.mission_state.value == state; });
}

const aerie_msgs::ack_t* FleetWatch::ack_for(std::int64_t ref_id) const {
  for (const aerie_msgs::ack_t& a : acks)
    if (a.ref_id == ref_id) return &a;
  return nullptr;
}

}  // namespace aerie::test::security
