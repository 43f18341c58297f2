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
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/free_area.hpp"

namespace aerie::sil {

struct ScoreOptions {
  double fov_deg = 90;             // [deg] camera lateral field of view
  double aspect = 0.75;            // [-] footprint length along track over its width
  double segment_m = 2.0;          // [m] longest straight piece of a trajectory for the footprints
  double airborne_height_m = 0.6;  // [m] above the ground: airborne (legs stand at 0.35 m)
};

struct AgentScore {
  int id = 0;
  double distance_m = 0;
  std::string final_state = "UNKNOWN";
  double rtk_fix_fraction = 0;
  double position_rmse_m = 0;
  long odometry_samples = 0;  // used for the RMSE
};

struct MissionScore {
  double coverage_ratio = 0;
  double min_separation_m = 0;  // infinity as a large number when no pair was airborne
  double exploration_makespan_s = 0;
  std::vector<AgentScore> agents;
};

class MissionScorer {
 public:
  // @param area the free area the mission covers (coverage/compute_free_area).
  MissionScorer(coverage::FreeArea area, ScoreOptions options = {});

  void truth(const aerie_msgs::sim_ground_truth_t& msg);
  void status(const aerie_msgs::agent_status_t& msg);
  void odometry(const aerie_msgs::odometry_t& msg);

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
  };
  void close_segment(Track& t, const Eigen::Vector3d& end);
  // Compares odometry with truth interpolated at its stamp; false when truth does not span it.
  bool compare(Track& t, const aerie_msgs::odometry_t& o);

  coverage::FreeArea area_;
  ScoreOptions options_;
  std::map<int, Track> tracks_;
  std::vector<coverage::Swath> swaths_;
  double min_separation_ = 1e9;
  std::optional<std::int64_t> explore_first_, explore_last_;
};

}  // namespace aerie::sil
