// Delivery of a held disc (mission state DROPOFF): to the drop box under the ground station's
// semaphore, or into the dropping zone by a rule each MAV follows alone when the semaphore cannot
// be had. It drives the navigator with one leg at a time (the navigator keeps the exploration
// path it interrupted, for the resume after the drop) and releases the disc through a callback.
//
// Geometry (enu, metres; slot k = (agent id - 1) mod `slots`, angle a_k = first_angle +
// k 360 deg / slots about the box centre):
//   waiting point W_k    box + wait_radius (cos a_k, sin a_k), at the exploration altitude;
//   transit ring         radius transit_radius > wait_radius about the box: a MAV reaches W_k by
//                        flying radially to the ring, along it in chords of at most ring_step,
//                        then radially in; it leaves the same way back to where it left
//                        the exploration path. So it never crosses the box's airspace nor another
//                        MAV's waiting point (transit_radius - wait_radius apart). The ring is a
//                        band to fly along, not a string of points to reach: a MAV held off a
//                        ring waypoint by another MAV's collision avoidance goes on to the next
//                        (held_off_*), so two MAVs whose ring waypoints lie within each other's
//                        avoidance distance never hold each other there.
//   zone drop point Z_k  zone centre + zone_drop_radius (cos a_k, sin a_k), pulled towards the
//                        centre until inside the dropping zone polygon.
//
// Box (semaphore):  fly to W_k -> request the lease -> wait (queued) -> granted, the grant's
// fencing token current and enough lease left for the whole drop leg (down to drop_height above
// the box top in one straight leg from W_k, settle, release, back up to W_k, plus
// lease_reserve) -> descend -> settle -> magnet off -> wait release_time -> back to W_k -> free
// the lease -> transit out -> done (DELIVERED). If the lease ends or its token changes before
// the release, the MAV climbs out with the disc, back to W_k, and asks again.
//
// Dropping zone (no semaphore: the ground link is in fallback on arrival at W_k, the lease client
// went UNREACHABLE, or no grant came within grant_timeout): the same moves over Z_k instead of
// the box, but the permission is a time slot on the shared clock (GNSS time in the field, the
// simulated clock in SIL): slot k is [t0 + (n slots + k) zone_slot, t0 + (n slots + k + 1)
// zone_slot) for every integer n, t0 the clock's epoch. A MAV leaves W_k towards Z_k only when
// what is left of its slot covers the whole zone leg plus zone_guard, and never descends after
// its slot ended. No message is needed, so lost messages, a dead ground station or lost
// odometry (collision avoidance blind) change nothing: two MAVs are never over the zone at once
// as long as their clocks agree to within zone_guard and their ids differ modulo `slots` (at
// least as many slots as MAVs). Were the clocks to disagree, the drop points and waiting points
// are still apart (2 zone_drop_radius sin(180 deg / slots)), each MAV transits at its own
// exploration altitude, and the descent is vertical over its own point.
//
// Pure logic on the executor's clock, no timers: update() is called from the control step.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "aerie_msgs/arena_t.hpp"
#include "agent/navigation/navigator.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/time.hpp"
#include "semaphore/lease_client.hpp"

namespace aerie::delivery {

using namespace std::chrono_literals;

struct DeliveryConfig {
  int slots = 3;                    // waiting points, zone drop points and zone time slots, >= 1
  double first_angle_deg = 180;     // [deg] enu, of slot 0's waiting point about the box
  double wait_radius_m = 4.0;       // [m] waiting points from the box centre
  double transit_radius_m = 7.0;    // [m] the ring MAVs move around the box on, > wait radius
  double ring_step_deg = 45;        // [deg] longest chord of the ring, 1 .. 90
  double drop_height_m = 1.0;       // [m] body origin above the box top (zone: ground) at release
  double drop_tolerance_m = 0.15;   // [m] horizontal distance to the drop point to release ...
  double drop_speed_mps = 0.2;      // [m/s] ... while slower than this
  Duration release_time = 1s;       // magnet off, then this long over the drop point
  Duration settle_timeout = 10s;    // not settled over the drop point by then: climb out, retry
  Duration grant_timeout = 60s;     // waiting for the box this long: the dropping zone instead
  Duration lease_reserve = 3s;      // lease (or slot) left beyond the estimated leg
  Duration rerequest_after = 2s;    // a lease too short for the drop: ask again after this
  double zone_drop_radius_m = 3.0;  // [m] zone drop points from the zone's centre
  Duration zone_slot = 25s;         // length of one MAV's time slot over the zone
  Duration zone_guard = 2s;         // clock disagreement and slack the slot must also cover
  // A waypoint on the ring (not a waiting point, drop point or the way back's end) counts as
  // passed once the MAV has been held off it, within held_off_radius and slower than
  // held_off_speed, for held_off: another MAV's collision avoidance keeps it there, and the ring
  // is a band to fly along, not a point to reach. The radius is the collision avoidance's
  // planned clearance (min distance + margin, set by the agent).
  double held_off_radius_m = 3.0;   // [m] > 0
  double held_off_speed_mps = 0.3;  // [m/s] > 0
  Duration held_off = 2s;           // > 0
  double speed_mps = 2.0;           // [m/s] the navigator's speed (for the time estimates)
  double acceleration_mps2 = 4.0;   // [m/s^2] the navigator's acceleration (ditto)
};

// @throws std::invalid_argument naming what is out of range (the ranges of the fields above;
// the transit radius must exceed the waiting radius).
void check_config(const DeliveryConfig& c);

// The drop site of an arena: the box centre (z = the box top) and the dropping zone.
struct DropSite {
  Eigen::Vector3d box = Eigen::Vector3d::Zero();          // [m] [enu]
  std::vector<Eigen::Vector2d> zone;                      // [m] [enu] polygon; empty: none
  Eigen::Vector2d zone_centre = Eigen::Vector2d::Zero();  // [m] [enu] its centroid (or the box)
  double ground_z = 0;  // [m] [enu] height of the ground in the zone (drop_site(): 0)
};

// From the mission's arena (dropbox, dropping_zone). @throws std::invalid_argument for a
// non-finite coordinate or a zone with fewer than 3 points (other than none).
DropSite drop_site(const aerie_msgs::arena_t& arena);

// The geometry above, for slot `slot` (0 .. slots - 1), horizontal [m] [enu].
int slot_of(std::int32_t agent_id, const DeliveryConfig& c);
Eigen::Vector2d waiting_point(const DropSite& s, int slot, const DeliveryConfig& c);
Eigen::Vector2d zone_drop_point(const DropSite& s, int slot, const DeliveryConfig& c);
// Horizontal waypoints from `from` to `to` around the box: straight when the segment keeps
// outside the transit ring's inside (both ends outside it and the segment clear of it), else
// radially to the ring, along it, and radially to `to`. The last point is `to`; `from` is not
// included.
std::vector<Eigen::Vector2d> route_around_box(const DropSite& s, const Eigen::Vector2d& from,
                                              const Eigen::Vector2d& to, const DeliveryConfig& c);
// Zone slots on the shared clock: the end of slot `slot`'s current occurrence if `now` lies in
// it, else std::nullopt.
std::optional<Time> zone_slot_end(Time now, int slot, const DeliveryConfig& c);
// [s] a straight rest-to-rest leg of `length` metres at the configured speed and acceleration.
double leg_time_s(double length, const DeliveryConfig& c);

// name_of: "DROP_BOX", "DROPPING_ZONE".
AERIE_ENUM(Target, std::uint8_t, kDropBox, kDroppingZone);
// name_of: "TO_WAIT", "WAITING", "APPROACH", "SETTLE", "RELEASE", "CLIMB", "BACK", "LEAVE",
// "DONE", "IDLE". APPROACH (down to the drop point), SETTLE, RELEASE and CLIMB (out with the
// disc when the permission ended) are the drop; BACK returns to the waiting point.
AERIE_ENUM(Phase, std::uint8_t, kToWait, kWaiting, kApproach, kSettle, kRelease, kClimb, kBack,
           kLeave, kDone, kIdle);

// True in the phases of the drop itself, between leaving the waiting point and coming back up
// (the box's or the zone's airspace; BACK included until it is out).
bool dropping(Phase p);

struct Dropped {
  Target target = Target::kDropBox;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu] where it was released
  std::int64_t fencing_token = 0;                      // the lease's (box), 0 in the zone
};

class Delivery {
 public:
  // @pre lease and navigator outlive the delivery.
  // @throws std::invalid_argument for a config out of range (see the fields).
  Delivery(DeliveryConfig config, std::int32_t agent_id, LeaseClient& lease,
           navigation::Navigator& navigator);

  // Starts a delivery from `position` [m] [enu]; the MAV flies at enu z = `altitude` [m] between
  // the drops; after the drop it flies back to `resume_to` (where the exploration was left, so
  // no part of the sweep is skipped) and is done there. Replaces a delivery under way (whose
  // lease is released first).
  void start(Time now, const Eigen::Vector3d& position, const DropSite& site, double altitude,
             const Eigen::Vector3d& resume_to);
  // Advances on the estimate; `ground_station_gone` is the ground link's fallback. The disc is
  // released through `release` (magnet off); the result once, when the MAV is back on its way.
  std::optional<Dropped> update(Time now, const Eigen::Vector3d& position,
                                const Eigen::Vector3d& velocity, bool ground_station_gone);
  // Leaving DROPOFF otherwise: the lease is released (or the request withdrawn); idle.
  void stop();

  std::function<void()> release;  // magnet off

  Phase phase() const { return phase_; }
  Target target() const { return target_; }
  bool released() const { return released_; }
  int slot() const { return slot_; }
  // The reason of the last move to the dropping zone (empty while at the box).
  const std::string& zone_reason() const { return zone_reason_; }

 private:
  void go(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  void fly_route(Time now, const Eigen::Vector3d& from, const std::vector<Eigen::Vector2d>& r);
  bool next_leg(Time now, const Eigen::Vector3d& from);
  // The current route leg is done: the navigator arrived, or (a ring waypoint with more legs to
  // follow) the MAV is held off it.
  bool leg_done(Time now, const Eigen::Vector3d& p, const Eigen::Vector3d& v);
  void to_zone(std::string reason);
  // Time [s] the drop leg takes from the waiting point and back, with the settling and release.
  double drop_leg_s() const;
  // True while the drop may go on: the lease (box: the grant's token, enough time) or the slot.
  bool permitted(Time now, double needed_s) const;
  Eigen::Vector3d drop_point() const;
  Dropped finish();
  void abandon_drop(Time now, const Eigen::Vector3d& p);

  DeliveryConfig config_;
  std::int32_t agent_id_;
  int slot_;
  LeaseClient& lease_;
  navigation::Navigator& nav_;
  DropSite site_;
  double altitude_ = 0;
  Eigen::Vector3d resume_to_ = Eigen::Vector3d::Zero();
  Phase phase_ = Phase::kIdle;
  Target target_ = Target::kDropBox;
  std::vector<Eigen::Vector3d> legs_;                  // what is left of the current route
  Eigen::Vector3d leg_end_ = Eigen::Vector3d::Zero();  // where the current route leg goes
  std::optional<Time> held_off_since_;
  Time waiting_since_{}, phase_since_{}, next_request_{};
  std::int64_t token_ = 0;  // the grant the drop is under
  bool released_ = false;
  std::string zone_reason_;
};

}  // namespace aerie::delivery
