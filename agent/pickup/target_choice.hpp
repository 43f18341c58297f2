// Which tracked object to pick next (paper: "Object Detection, Tracking, and Servoing", the
// Challenge 3 state machine): the closest valid small disc inside the MAV's own region(s) of the
// mission, outside the dropping zone and away from the drop box, not attempted too often, and not
// one another MAV reports carried or delivered. Pure logic over the tracker's tracks; all
// positions in `enu` [m], horizontal distances only.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <vector>

#include "aerie_msgs/polygon_t.hpp"
#include "aerie_msgs/region_t.hpp"
#include "agent/tracking/object_tracker.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/time.hpp"

namespace aerie::pickup {

struct TargetRules {
  // Pick at all: off, the agent only looks, tracks and reports.
  bool enabled = true;
  int max_attempts = 3;              // a track attempted this many times is never chosen again
  double dropbox_clearance_m = 2.0;  // [m] nothing within this of the drop box centre
  double skip_radius_m = 0.6;        // [m] a track this close to a taken object is skipped
  // Chosen only this close to the MAV (horizontally), well inside the view, so the braking and
  // the tilt of the approach do not push it out of the image ...
  double max_distance_m = 3.5;  // [m]
  int moving_min_hits = 6;      // ... and a moving one after this many detections (its velocity)
  double reacquire_radius_m = 1.0;  // [m] a lost target's successor lies this close to it
  // A track not detected for this long is not live: never chosen as a target (a pick would start
  // on a disc out of sight, and the servo give it up at once as lost), and when it is the target,
  // its successor is looked for.
  Duration reacquire_after = std::chrono::milliseconds(400);
};

// Where the MAV may pick.
struct TargetArea {
  std::vector<aerie_msgs::region_t> regions;  // the mission's own regions (empty: nowhere)
  aerie_msgs::polygon_t dropping_zone{};      // empty polygon: none
  Eigen::Vector2d dropbox = Eigen::Vector2d::Zero();
};

// Point in a simple polygon (even-odd rule; a polygon of fewer than 3 points contains nothing).
bool contains(const aerie_msgs::polygon_t& polygon, const Eigen::Vector2d& p);
// Inside the outer ring and in none of the holes.
bool contains(const aerie_msgs::region_t& region, const Eigen::Vector2d& p);

// Why a track is or is not a target (for logs and tests).
AERIE_ENUM(TargetVerdict, std::int8_t, kValid, kUnconfirmed, kLarge, kOutsideRegion,
           kInDroppingZone, kNearDropbox, kTooManyAttempts, kTakenByOther);

// `attempts`: track id -> pick attempts so far. `taken`: horizontal positions of objects other
// MAVs report carried (PICKED) or delivered.
TargetVerdict judge(const tracking::Track& track, const TargetArea& area,
                    const std::map<int, int>& attempts, const std::vector<Eigen::Vector2d>& taken,
                    const TargetRules& rules);

// The id of the valid live track (detected within reacquire_after of `now_s` [s], the tracker's
// clock) closest (horizontally) to `mav`, if any, within max_distance_m of it (moving ones with
// moving_min_hits detections).
std::optional<int> choose_target(const std::vector<tracking::Track>& tracks,
                                 const Eigen::Vector3d& mav, double now_s, const TargetArea& area,
                                 const std::map<int, int>& attempts,
                                 const std::vector<Eigen::Vector2d>& taken,
                                 const TargetRules& rules);

// When the target's track has ended or not been detected for reacquire_after at `now_s` [s]
// (the tracker's clock), the track that carries on from it: same colour and class, detected
// after it, within reacquire_radius_m plus its speed times the time since of its position
// predicted to that detection or of where it was (a disc that turned leaves its prediction);
// the closest one. `target` is the target as last tracked. std::nullopt: keep the target as it is.
std::optional<int> reacquire(const std::vector<tracking::Track>& tracks,
                             const tracking::Track& target, double now_s, const TargetRules& rules);

}  // namespace aerie::pickup
