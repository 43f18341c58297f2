// Visual servoing onto a small disc and the pick (paper: "Object Detection, Tracking, and
// Servoing", "Gripper"): the tracked position and velocity of the target are turned into the
// controller's reference for the gripper pad, which sits `pad_offset_m` below the body origin
// (rotated with the body). Phases, as a transition table (servo.cpp):
//
//   ALIGN   -CENTRED->   DESCEND   the pad follows the target horizontally (the gap closed at
//                                  most approach_speed faster than the target moves) and goes
//                                  down only inside the cone above the target (height at least
//                                  offset / tan(cone_half_angle), so the disc stays in view) to
//                                  ball_height above it; CENTRED: inside the ball (offset <
//                                  ball_radius, height within ball_height_tolerance of
//                                  ball_height) and slower than max_relative_speed against it.
//                                  Magnet on.
//   DESCEND -OFF_CENTRE-> ALIGN    offset above abort_radius: back up into the cone, magnet off.
//   DESCEND -CONTACT->   LIFT      the Hall sensors report the disc at the pad ...
//   DESCEND -STALLED->   LIFT      ... or (lift_on_stalled_descent) the descent at contact_speed
//                                  towards press_m under the target stalled for stall_for.
//   LIFT    -HELD->      PICKED    climbed to the exploration altitude with the contact holding.
//   LIFT    -EMPTY->     ALIGN     no contact once the pad is hold_check_height over where it
//                                  touched (or at the altitude): another try from there, inside
//                                  the cone close above the disc (retries), magnet off.
//   ALIGN/DESCEND/LIFT -GIVE_UP-> FAILED   time-out, the target's track lost (ALIGN, DESCEND),
//                                  or no retries left; magnet off.
//
// Pure logic: the agent calls update() at the control rate and hands horizon() to the
// controller. Positions [m] and velocities [m/s] in `enu`, times on the agent's clock.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agent/estimation/eskf.hpp"
#include "agent/navigation/setpoint.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/time.hpp"

namespace aerie::pickup {

struct ServoConfig {
  double pad_offset_m = 0.3;             // [m] magnet pad below the body origin [body -z]
  double cone_half_angle_deg = 35;       // [deg] descend only inside this cone above the target
  double ball_radius_m = 0.04;           // [m] centred: horizontal pad offset below this ...
  double ball_height_m = 0.6;            // [m] ... with the pad this high over the target ...
  double ball_height_tolerance_m = 0.1;  // [m] ... to within this ...
  double max_relative_speed_mps = 0.12;  // [m/s] ... and this slow against it
  double abort_radius_m = 0.1;           // [m] descent: back up when the offset exceeds this
  double approach_speed_mps = 1.5;       // [m/s] the reference closes the gap at most this fast
  double descent_speed_mps = 0.6;        // [m/s] inside the cone
  double contact_speed_mps = 0.2;        // [m/s] the last descent, magnet on
  double press_m = 0.15;                 // [m] the last descent aims this far under the target
  double lift_speed_mps = 1.0;           // [m/s]
  double hold_check_height_m = 0.5;      // [m] lifted this far without contact: not held
  bool lift_on_stalled_descent = true;   // a stalled descent without contact lifts too
  double stall_speed_mps = 0.05;         // [m/s] stalled: slower than this ...
  Duration stall_for = std::chrono::milliseconds(500);    // ... for this long
  Duration timeout = std::chrono::seconds(45);            // the whole pick
  Duration lost_after = std::chrono::milliseconds(1500);  // target not detected for this long
  int retries = 1;                                        // lifts without the disc before giving up
  double altitude_tolerance_m = 0.3;  // [m] the lift ends this close to the altitude
};

AERIE_ENUM(ServoPhase, std::int8_t, kAlign, kDescend, kLift, kPicked, kFailed);
AERIE_ENUM(ServoEvent, std::int8_t, kCentred, kOffCentre, kContact, kStalled, kHeld, kEmpty,
           kGiveUp);

struct ServoTransition {
  ServoPhase from;
  ServoEvent event;
  ServoPhase to;
};

// The target as the tracker has it.
struct ServoTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu] at `stamp`
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // [m/s] [enu] horizontal
  Time stamp;                                          // the time `position` is for
  Time seen;                                           // its last detection
};

class Servo {
 public:
  // Starts in ALIGN from the MAV's state `est` at `now`; `altitude_m` is the exploration
  // altitude (enu z of the body) the lift returns to.
  // @throws std::invalid_argument for a config whose speeds, radii or angle are not positive.
  Servo(ServoConfig config, double altitude_m, Time now, const estimation::Estimate& est);

  // One control step: the phase after it. `target` nullopt: no track of it any more.
  // `contact`: the gripper's Hall sensors. The reference is sampled at now + k step, k < n.
  ServoPhase update(Time now, const estimation::Estimate& est,
                    const std::optional<ServoTarget>& target, bool contact, Duration step, int n);

  ServoPhase phase() const { return phase_; }
  bool magnet() const { return magnet_; }
  bool done() const { return phase_ == ServoPhase::kPicked || phase_ == ServoPhase::kFailed; }
  // The body reference for the controller (now, now + step, ...), from the last update.
  const std::vector<navigation::Setpoint>& horizon() const { return horizon_; }
  // Why the pick failed (empty otherwise).
  const std::string& reason() const { return reason_; }
  // The contact was seen during this pick; the horizontal pad offset from the target then [m].
  bool touched() const { return touched_; }
  std::optional<double> contact_offset_m() const { return contact_offset_; }
  // Lifts done so far.
  int lifts() const { return lifts_; }

  static std::span<const ServoTransition> table();

 private:
  void fire(ServoEvent e, std::string reason = {});

  ServoConfig c_;
  double altitude_m_;
  Time start_, last_;
  double yaw_ = 0;
  ServoPhase phase_ = ServoPhase::kAlign;
  bool magnet_ = false, touched_ = false;
  std::optional<double> contact_offset_;
  int lifts_ = 0;
  std::string reason_;
  Eigen::Vector2d ref_xy_ = Eigen::Vector2d::Zero();  // [m] pad reference, horizontal
  double ref_z_ = 0;                                  // [m] pad reference, height
  double lift_from_z_ = 0;                            // [m] the pad's height when LIFT began
  bool lifting_ = false;                              // LIFT at the previous update
  std::optional<Time> stalled_since_;
  std::vector<navigation::Setpoint> horizon_;
};

}  // namespace aerie::pickup
