// The simulated world: MAVs (rigid bodies with an attitude loop standing in for the autopilot),
// wind, Challenge 3 objects and the drop box, the Challenge 1 platform on its figure eight, and
// the event log. It advances in fixed physics steps on an executor timer (start()), or by step()
// in tests. Each random component has its own std::mt19937_64 seeded from the scenario seed, so
// a run is a function of (scenario, seed, commands).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "aerie_msgs/sim_event_kind_t.hpp"
#include "agent/hal/hal.hpp"
#include "protocol/executor.hpp"
#include "protocol/geodesy.hpp"
#include "sim/scenario.hpp"

namespace aerie::sim {

// What happened: an aerie_msgs::sim_event_kind_t constant (CRASH, LANDED, COLLISION, PICKUP, ...),
// the kinds the simulator publishes in sim_event_t.
using EventKind = std::int8_t;

// The kind's name as events.log writes it: the constant's name in lower case ("pickup_failed").
std::string event_kind_name(EventKind kind);

struct Event {
  double t_s = 0;      // [s] since the start
  EventKind kind = 0;  // a sim_event_kind_t constant
  int body = 0;        // MAV id (or first body)
  int other = 0;       // second body (object id, other MAV), 0 if none
  double value = 0;    // impact speed [m/s], distance [m], ... (kind-specific)
  std::string detail;  // e.g. "FIXED->FLOAT", "in_box"
};

struct MavState {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // [m] [enu]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    // [m/s] [enu]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();       // [m/s^2] [enu] kinematic, last step
  double roll = 0, pitch = 0, yaw = 0;                   // [rad] Z-Y-X
  double yaw_rate = 0;                                   // [rad/s]
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  // [rad/s] [body]
  Eigen::Quaterniond orientation() const;
  hal::AttitudeThrustCommand command;
  bool armed = false;
  bool on_ground = true;
  bool crashed = false;
  double thrust_force_n = 0;  // [N] actual, last step
  double charge_ah = 0;       // [Ah] left in the battery
  double current_a = 0;       // [A]
  double voltage_v = 0;       // [V] terminal
  // Standing on the platform's deck: where, in the deck's frame [m], and the yaw relative to
  // its heading [rad] (x, y, yaw); it rides the deck rigidly.
  std::optional<Eigen::Vector3d> on_deck;
  bool magnet_on = false;
  int carrying = -1;  // object index, -1 if none
};

struct ObjectState {
  int id = 0;                                          // 100 + index
  std::int8_t kind = 1;                                // body_state_t::KIND_*
  std::int8_t color = 0;                               // object_color_t
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu] centre of its top face
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [m/s] [enu]
  double heading = 0;                                  // [rad] for moving objects
  double speed = 0;                                    // [m/s] for moving objects
  bool moving = false;
  int carried_by = 0;  // MAV id, 0 if none
  bool falling = false;
  bool delivered = false;  // landed in the drop box or the dropping zone (the box's sensing)
  double mass_kg = 0.5;
  // The ferromagnetic plate (seeded per object, Objects): its centre's offset from the object's
  // centre [m] [enu] and the paint over it [m].
  Eigen::Vector2d plate_offset = Eigen::Vector2d::Zero();
  double paint_m = 0;
  // While held: the force the magnet holds it with [N], and where it hangs relative to the pad
  // [m] [body]. The last MAV that held it (0: none yet), to whom a delivery is credited.
  double hold_force_n = 0;
  Eigen::Vector3d held_offset_body = Eigen::Vector3d::Zero();
  int last_carrier = 0;
};

// Part of a circle of radius `r` whose centre is `d` from the centre of a circle of radius `R`
// that lies inside the latter (0..1): the magnet's face over the plate.
double circle_overlap_fraction(double r, double R, double d);

struct PlatformState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu] deck centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double heading = 0;  // [rad]
  double s = 0;        // [m] arc length along the figure eight
  double start_s = 0;  // [m] arc length at t = 0
};

// The figure eight of Challenge 1: two circles of radius r whose centres are d apart (on the
// east axis, symmetric about the origin), joined by two straights crossing at the origin; then
// turned by `heading_rad` about the origin and moved to `centre` (the scenario's
// platform.heading_deg and platform.centre_m).
class FigureEight {
 public:
  FigureEight(double radius, double centre_distance,
              const Eigen::Vector2d& centre = Eigen::Vector2d::Zero(), double heading_rad = 0);
  double length() const { return length_; }
  // Position [m] and unit tangent at arc length s (wrapped into one lap).
  Eigen::Vector2d point(double s, Eigen::Vector2d* tangent = nullptr) const;
  // Distance [m] from p to the track centre line.
  double distance_to(const Eigen::Vector2d& p) const;

 private:
  double r_, d_, alpha_, l_, arc_, length_;
  Eigen::Vector2d centre_;
  Eigen::Matrix2d rot_;  // enu <- the track's own frame
};

// Arc length travelled by the platform after t seconds on the speed schedule (the last speed
// holds after the schedule's end).
double schedule_distance(const std::vector<SpeedStep>& schedule, double t_s);
double schedule_speed(const std::vector<SpeedStep>& schedule, double t_s);

class World {
 public:
  explicit World(Scenario scenario);

  // Steps the physics on `ex`: a step of 1/physics_rate_hz simulated seconds every
  // 1/(physics_rate_hz * rate) executor seconds (rate 1 in lockstep; the speed factor in real
  // time). @pre ex outlives the world (or stop()), rate > 0.
  void start(Executor& ex, double rate = 1.0);
  void stop() { timer_.reset(); }
  // One physics step of dt seconds (what the timer calls with dt = 1/physics_rate_hz).
  void step(double dt);

  const Scenario& scenario() const { return scenario_; }
  const LocalFrame& frame() const { return frame_; }
  double time_s() const { return t_; }
  // Simulated time since the start as an exact multiple of the timer's physics period.
  Duration elapsed() const { return period_ * static_cast<std::int64_t>(steps_); }
  std::uint64_t steps() const { return steps_; }

  std::vector<MavState>& mavs() { return mavs_; }
  const std::vector<MavState>& mavs() const { return mavs_; }
  MavState* mav(int id);
  const std::vector<ObjectState>& objects() const { return objects_; }
  std::vector<ObjectState>& objects() { return objects_; }
  const std::optional<PlatformState>& platform() const { return platform_; }
  const FigureEight& figure_eight() const { return figure_eight_; }
  Eigen::Vector3d wind() const { return scenario_.wind.mean_mps + gust_; }

  // Ground (or deck, or object top) height [m] under a horizontal position.
  double ground_height(const Eigen::Vector2d& p) const;
  // Whether a horizontal position is over the platform's deck.
  bool over_deck(const Eigen::Vector2d& p) const;
  // Mass [kg] of a MAV with what it carries.
  double total_mass(const MavState& m) const;

  // Actuation (what the HAL's command/arm/set_magnet reach).
  void command(int mav_id, const hal::AttitudeThrustCommand& cmd);
  bool arm(int mav_id, bool armed);
  void set_magnet(int mav_id, bool on);
  // Whether the Hall sensors of `mav_id` see a plate at the magnet (GripperParams: within
  // hall_range_m of the face and hall_max_offset_m of its axis), as of the last step.
  bool pad_contact(int mav_id) const;
  // Where the magnet's face of a MAV is with its shaft extended [m] [enu].
  Eigen::Vector3d magnet_face(const MavState& m) const;

  void log(Event e);
  const std::vector<Event>& events() const { return events_; }
  // How many events of `kind` were logged so far.
  int event_count(EventKind kind) const;
  // One line per event, fixed formatting: byte-identical for identical runs.
  void write_log(std::ostream& out) const;
  // Called for every event as it is logged (e.g. to print it).
  std::function<void(const Event&)> on_event;

 private:
  void place_objects();
  void step_mav(MavState& m, double dt);
  void step_objects(double dt);
  void step_gripper(MavState& m, double dt);
  void check_collisions();
  Eigen::Vector3d pad_position(const MavState& m) const;

  Scenario scenario_;
  LocalFrame frame_;
  FigureEight figure_eight_;
  double t_ = 0;
  Duration period_{};
  std::uint64_t steps_ = 0;
  std::vector<MavState> mavs_;
  std::vector<ObjectState> objects_;
  std::optional<PlatformState> platform_;
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  // One contact of a magnet face with an object: its force at the touch, and whether the
  // latch was decided (once per contact).
  struct Contact {
    int object = -1;
    double force_n = 0;
    bool decided = false;
  };
  void decide_latch(MavState& m, Contact& c);
  std::optional<std::string> landing_place(const ObjectState& o) const;

  std::mt19937_64 wind_rng_, object_rng_;
  std::vector<std::vector<bool>> in_contact_;  // MAV pair currently closer than the radius
  std::vector<Contact> contact_;               // per MAV: the face on an object, if any
  std::vector<bool> hall_;                     // per MAV: what the Hall sensors see
  std::vector<Event> events_;
  std::map<EventKind, int> event_counts_;
  TimerHandle timer_;
};

}  // namespace aerie::sim
