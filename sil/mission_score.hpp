// Scoring of a simulated mission from what crossed the bus: the simulator's ground truth
// (sim_ground_truth_t), the agents' status (agent_status_t) and odometry (odometry_t). The same
// scorer runs live on a bus (lockstep or real time) and offline over a recorded flight log, so a
// multi-process demo and a lockstep test are scored by the same code.
//
// What it measures (the figures of `aerie demo`'s summary.json):
//   coverage_ratio      area seen by the nadir cameras along the TRUE trajectories of agents in
//                       EXPLORE, over the free area. A footprint is the rectangle under the MAV:
//                       width 2 h tan(fov/2) across the direction of flight, aspect * width
//                       along it, h the true height above the ground (z = 0); attitude tilt is
//                       ignored. Trajectories are cut into straight pieces of at most
//                       `segment_m`.
//   min_separation_m    smallest true distance between two MAVs while either is airborne.
//   exploration_makespan_s  first status in EXPLORE of any agent to the last agent leaving it.
//   per agent: distance_m (true path length), final_state (mission state name),
//              rtk_fix_fraction (status reports with FIXED over all reports while airborne),
//              position_rmse_m (odometry position against truth interpolated at its stamp,
//              while airborne).
// Collisions and crashes are the simulator's world events; the caller counts them.
//
// The Challenge 3 trial, from the simulator's world events (sim_event_t: the drop box's own
// sensing, the gripper's physics), the ground truth and the agents' object reports
// (object_report_t):
//   discs_delivered     small objects that landed in the drop box or the dropping zone
//                       (LANDED_OBJECT "in_box COLOUR" / "dropping_zone COLOUR"),
//                       discs_in_box + discs_in_zone;
//   points              their points by colour (the fleet file's points table);
//   detections          distinct (agent, track) pairs the agents reported DETECTED;
//   pick_attempts       PICKUP_ATTEMPT reports of the agents (servoing attempts);
//   touches             contacts of a magnet that was on with an object (PICKUP and
//                       PICKUP_FAILED events: the magnet touched it);
//   picks               PICKUP events (the magnet latched and held the object's weight);
//   discs_lost          LOST events (a held object torn off in flight);
//   dropbox_violations  times two MAVs came to be inside the drop box's airspace together (per
//                       pair, from the ground truth; ScoreOptions::dropbox).
//   per agent: delivered, points (credited to the last MAV that held the object), picks,
//              pick_attempts, touches, lost, detections.
// touches, picks and discs_lost count every event of their kind (a receiver that missed one
// still counts it from the kind_count of the next of its kind); the rest count what arrived.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/free_area.hpp"
#include "protocol/points_table.hpp"

namespace aerie::sil {

// The drop box's airspace: a square of side 2 half_side_m around `centre` [m] [enu], from the
// ground up to height_m (sim/scenario.hpp Objects: the box's side plus the margin each side).
struct BoxAirspace {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double half_side_m = 1.5;
  double height_m = 4.0;
  bool contains(const Eigen::Vector3d& p) const {
    return std::abs(p.x() - centre.x()) <= half_side_m &&
           std::abs(p.y() - centre.y()) <= half_side_m && p.z() <= height_m;
  }
};

struct ScoreOptions {
  double fov_deg = 90;             // [deg] camera lateral field of view
  double aspect = 0.75;            // [-] footprint length along track over its width
  double segment_m = 2.0;          // [m] longest straight piece of a trajectory for the footprints
  double airborne_height_m = 0.6;  // [m] above the ground: airborne (legs stand at 0.35 m)
  PointsTable points;              // per delivered object, by colour
  std::optional<BoxAirspace> dropbox;  // unset: no violations are scored
};

struct AgentScore {
  int id = 0;
  double distance_m = 0;
  std::string final_state = "UNKNOWN";
  double rtk_fix_fraction = 0;
  double position_rmse_m = 0;
  long odometry_samples = 0;  // used for the RMSE
  int delivered = 0;
  int points = 0;
  int picks = 0;
  int pick_attempts = 0;
  int touches = 0;
  int lost = 0;
  int detections = 0;
};

struct MissionScore {
  double coverage_ratio = 0;
  double min_separation_m = 0;  // infinity as a large number when no pair was airborne
  double exploration_makespan_s = 0;
  int discs_delivered = 0;
  int discs_in_box = 0;
  int discs_in_zone = 0;
  int points = 0;
  int detections = 0;
  int pick_attempts = 0;
  int touches = 0;
  int picks = 0;
  int discs_lost = 0;
  int dropbox_violations = 0;
  std::vector<AgentScore> agents;
};

class MissionScorer {
 public:
  // @param area the free area the mission covers (coverage/compute_free_area).
  MissionScorer(coverage::FreeArea area, ScoreOptions options = {});

  void truth(const aerie_msgs::sim_ground_truth_t& msg);
  void status(const aerie_msgs::agent_status_t& msg);
  void odometry(const aerie_msgs::odometry_t& msg);
  void event(const aerie_msgs::sim_event_t& msg);
  void object_report(const aerie_msgs::object_report_t& msg);

  // The figures so far (coverage is computed here: exact union, tens of ms).
  MissionScore score() const;

 private:
  struct Track {
    std::optional<Eigen::Vector3d> last;  // newest truth position
    std::int64_t last_utime = 0;
    Eigen::Vector3d segment_start = Eigen::Vector3d::Zero();
    bool in_segment = false;
    double distance = 0;
    bool exploring = false;
    std::string state = "UNKNOWN";
    long reports_airborne = 0, reports_fixed = 0;
    double error_sq = 0;
    long error_n = 0;
    std::deque<std::pair<std::int64_t, Eigen::Vector3d>> history;  // recent truth [us], [m]
    std::deque<aerie_msgs::odometry_t> pending;                    // newer than the newest truth
    int delivered = 0, points = 0, picks = 0, pick_attempts = 0, touches = 0, lost = 0;
    std::set<std::int32_t> tracks_detected;
  };
  void close_segment(Track& t, const Eigen::Vector3d& end);
  void delivery(const aerie_msgs::sim_event_t& msg);
  // Compares odometry with truth interpolated at its stamp; false when truth does not span it.
  bool compare(Track& t, const aerie_msgs::odometry_t& o);

  coverage::FreeArea area_;
  ScoreOptions options_;
  std::map<int, Track> tracks_;
  std::vector<coverage::Swath> swaths_;
  double min_separation_ = 1e9;
  std::optional<std::int64_t> explore_first_, explore_last_;
  // Events by kind: received, and the highest kind_count seen (the world's count).
  std::map<std::int8_t, int> events_received_, events_counted_;
  int in_box_ = 0, in_zone_ = 0, points_ = 0;  // received deliveries
  std::set<std::pair<int, int>> sharing_box_;  // MAV pairs inside the box's airspace together
  int dropbox_violations_ = 0;
};

}  // namespace aerie::sil
