// The autonomy stack of one MAV as a node: estimator -> navigator -> collision avoidance ->
// tracking controller -> HAL, driven by the mission state machine, talking to the fleet through
// GroundLink (missions, commands, acks, ground-station heartbeat, RTK corrections), and
// reporting odometry at 5 Hz and agent_status_t at 1 Hz.
//
// What each mission state does (entered through MissionMachine's table):
//   IDLE      on the ground, disarmed; a mission may arrive; START takes off (after the
//             estimator's pre-flight check passes, else START is refused with its reason).
//   TAKEOFF   arm, climb at the launch point to the mission altitude.
//   EXPLORE   a Challenge 1 mission (TASK_LAND_ON_PLATFORM): the landing task flies instead
//             (agent/landing/platform_landing.hpp) on the mission's track, and its touchdown
//             (motors off) is the landing: LAND and LANDED at once. Otherwise:
//             fly the mission's waypoints from its start_index (or, after an interruption, from
//             the waypoint it was flying to); a newer mission replaces the path in flight.
//             The path's end starts another pass over the region, in the other
//             direction, while the trial lasts (trial.max_passes: at most that many, then LAND);
//             a disc held outside PICKUP (magnet on and Hall contact for held_confirm) is
//             delivered (PICKED -> DROPOFF).
//             While exploring, the camera's frames are searched for objects (agent/pickup/
//             ObjectSearch: detector, tracker, object reports); with pickup.enabled the closest
//             valid disc (pickup/target_choice.hpp) fires OBJECT_SEEN.
//   PICKUP    servo onto the target and grip it (pickup/servo.hpp): the servo's reference
//             replaces the navigator's; PICKED when held after the lift, PICK_FAILED (back to
//             EXPLORE at the remembered waypoint) on a time-out, a lost track or no hold.
//   PAUSE     hold where it is; RESUME returns to the state before the pause.
//   ABORT     climb to `safe_altitude_m` (or stay higher), hold; leaves by LAND or RETURN.
//   DROPOFF   deliver the held disc (delivery::Delivery): the drop box under the semaphore, or
//             the dropping zone by time slot without it; then DROPPED resumes EXPLORE at the
//             remembered waypoint. An object_report_t DELIVERED / DROPPED_IN_ZONE goes out.
//   RETURN    fly to above the launch point (climbing to the exploration altitude if lower),
//             then LAND. Trial time: TIME_UP -> RETURN as soon as the way home (distance /
//             speed, the descent, touchdown and trial.return_margin) would end after
//             trial.duration from START.
//   LAND      after the path ended (or RETURN): descend onto the launch point; after an
//             operator LAND: descend where it is. Touchdown -> LANDED, disarmed.
// Low battery -> RETURN. Every refused transition is logged and shown in the status' detail.
//
// Autonomous fallback: without the ground station's heartbeat for GroundLinkOptions::
// fallback_after the agent carries on with the mission it has (and a paused agent resumes,
// since nobody is left to resume it); when it ends it lands at the launch point. It never takes
// off without a mission and a START. When the link returns it reports its state at once and
// accepts commands again.
//
// The node never reads ground truth: it knows its MAV only through the HAL. It owns no thread
// and never sleeps: a control timer (100 Hz), telemetry timers and message reactions.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "agent/control/collision_avoidance.hpp"
#include "agent/control/loop_timing.hpp"
#include "agent/control/tracking_controller.hpp"
#include "agent/delivery/delivery.hpp"
#include "agent/estimation/estimator_node.hpp"
#include "agent/fleet/ground_link.hpp"
#include "agent/hal/hal.hpp"
#include "agent/landing/platform_config.hpp"
#include "agent/landing/platform_landing.hpp"
#include "agent/mission/mission_machine.hpp"
#include "agent/navigation/navigator.hpp"
#include "agent/perception/perception_params.hpp"
#include "agent/pickup/object_search.hpp"
#include "agent/pickup/servo.hpp"
#include "agent/pickup/target_choice.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"
#include "semaphore/lease_client.hpp"

namespace aerie {

// Landing presses the reference `below_takeoff_m` under the standing height at take-off, so it
// keeps pushing down whatever the vertical estimate's error; touchdown is the descent stalling:
// the reference at least `touchdown_push_m` below the estimate while the MAV moves slower than
// `touchdown_speed_mps` for `touchdown_for`. (An estimated height alone is not trusted: without
// RTK the vertical error can exceed the height of the last hover.) Then level at idle thrust,
// and disarmed when touchdown is confirmed.
struct LandingConfig {
  double below_takeoff_m = 0.5;      // [m]
  double touchdown_push_m = 0.3;     // [m]
  double touchdown_speed_mps = 0.1;  // [m/s]
  Duration touchdown_for = std::chrono::milliseconds(1500);
};

// The trial's end, the way a team's MAV does it: it keeps searching (pass after pass over its
// region) and is back on the ground at its launch point `duration` after START.
struct TrialConfig {
  Duration duration = std::chrono::minutes(20);  // from START to on the ground, > 0
  int max_passes = 0;  // passes over the region, then LAND at launch; 0: while time lasts
  Duration return_margin = std::chrono::seconds(30);  // added to the way home's estimate
};

// Every field is a parameter of aerie-agent (agent/agent_params.hpp declares them: name, unit,
// range, description); the initialisers are the defaults.
struct AgentConfig {
  std::int32_t id = 1;  // 1..header_t::MAX_AGENT
  Duration control_period = std::chrono::milliseconds(10);
  Duration odometry_period = std::chrono::milliseconds(200);
  Duration status_period = std::chrono::seconds(1);
  double safe_altitude_m = 10.0;  // [m] [enu z] ABORT climbs at least this high
  // A mission's arena origin must agree with the agent's frame origin to within these.
  double origin_tolerance_deg = 1e-7;       // [deg] latitude and longitude, ~1 cm
  double origin_height_tolerance_m = 0.01;  // [m]
  // Battery: state of charge from the open-circuit voltage (loaded voltage + current x internal
  // resistance), linear between empty and full.
  int battery_cells = 4;
  double battery_resistance_ohm = 0.015;               // [ohm] pack internal resistance
  double cell_full_v = 4.2, cell_empty_v = 3.3;        // [V]
  double low_battery_remaining = 0.15;                 // [-] RETURN below this ...
  Duration low_battery_for = std::chrono::seconds(5);  // ... for this long
  bool require_preflight = true;  // START refused until the estimator's check passes
  estimation::PreflightConfig preflight;
  estimation::EskfConfig estimator;
  navigation::NavigatorConfig navigation;
  control::ControllerConfig control;
  control::AvoidanceConfig avoidance;
  LandingConfig landing;
  fleet::GroundLinkOptions link;
  ::aerie::landing::PlatformConfig platform;  // Challenge 1: track, detectors, tracker
  // Challenge 3: the object search (tracker, reports), target choice and the servo of the pick.
  pickup::SearchConfig objects;
  pickup::TargetRules targets;
  pickup::ServoConfig servo;
  // The detector's own parameters: from the perception file (aerie-agent --perception,
  // deploy/agent/perception.yaml), not from this table.
  perception::PerceptionConfig perception;
  // Delivery; its speed and acceleration are the navigator's (set by the node).
  delivery::DeliveryConfig delivery;
  LeaseClientOptions lease;  // the drop-box semaphore client
  TrialConfig trial;
  // Magnet on and Hall contact this long outside PICKUP: a disc is held (delivered).
  Duration held_confirm = std::chrono::milliseconds(500);
};

// What the agent's picks came to so far (each PICKUP is one attempt).
struct PickCounts {
  int attempts = 0;  // PICKUP entered
  int touched = 0;   // the Hall sensors saw the disc during the attempt
  int picked = 0;    // held after the lift (PICKED)
  int failed = 0;    // PICK_FAILED (time-out, lost track, not held)
};

class AgentNode {
 public:
  // `frame` is the site's shared enu frame; a mission whose arena origin differs is refused.
  // @pre hal, bus, executor, signer and verifier outlive the node.
  // @throws std::invalid_argument for an agent id out of range.
  AgentNode(hal::Hal& hal, Bus& bus, Executor& executor, LocalFrame frame, const Signer& signer,
            Verifier& verifier, AgentConfig config = {});
  ~AgentNode();
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;

  mission::State state() const { return machine_.state(); }
  const std::optional<aerie_msgs::mission_t>& mission() const { return mission_; }
  // The latest refused transition or fault, as the status' detail shows it.
  const std::string& detail() const { return detail_; }
  bool fallback() const { return link_.fallback(); }
  // Exploration: from entering EXPLORE the first time to the end of the path [executor time].
  std::optional<Time> explore_started() const { return explore_started_; }
  std::optional<Time> explore_finished() const { return explore_finished_; }

  fleet::GroundLink& link() { return link_; }
  const estimation::EstimatorNode& estimator() const { return estimator_; }
  const navigation::Navigator& navigator() const { return navigator_; }
  const control::CollisionAvoidance& avoidance() const { return avoidance_; }
  // The control loop's ticks in wall time (measurement only).
  const control::LoopTiming& control_timing() const { return control_timing_; }
  // The setpoint handed to the controller at the last control step.
  const std::optional<navigation::Setpoint>& last_setpoint() const { return last_setpoint_; }
  // Challenge 3: the object tracks and the fleet's reports; the target of the pick in progress
  // (a track id of objects()), its servo, the picks so far, and whether a disc is held (magnet
  // on and contact).
  const pickup::ObjectSearch& objects() const { return search_; }
  std::optional<int> target() const { return target_; }
  const pickup::Servo* servo() const { return servo_ ? &*servo_ : nullptr; }
  const PickCounts& picks() const { return picks_; }
  bool carrying() const { return magnet_on_ && gripper_contact_; }
  // Delivery and the trial: the drop under way, discs released into the box and into the
  // dropping zone, passes over the region begun, when the trial started (START).
  const delivery::Delivery& delivery() const { return delivery_; }
  const LeaseClient& lease() const { return lease_; }
  int delivered_to_box() const { return delivered_box_; }
  int dropped_in_zone() const { return dropped_zone_; }
  int passes() const { return passes_; }
  std::optional<Time> trial_started() const { return trial_started_; }
  // Challenge 1: the landing task (active in EXPLORE of a TASK_LAND_ON_PLATFORM mission).
  const landing::PlatformLanding& platform_landing() const { return landing_; }

 private:
  std::string accept_mission(const aerie_msgs::mission_t& m);
  std::string accept_command(std::int8_t kind);
  // Feeds an event to the state machine; a refusal is logged and kept as the detail.
  bool fire(mission::Event e);
  void enter(mission::State from, mission::State to, mission::Event e);
  void control_step();
  void check_progress(const estimation::Estimate& e);
  // Challenge 1: the landing task on the mission's track (from the take-off on).
  void start_platform_landing();
  void fly_mission_path(const estimation::Estimate& e, bool resume);
  void publish_odometry();
  void publish_status();
  void battery(const hal::BatterySample& b);
  // Challenge 3: EXPLORE looks for a target; PICKUP servos onto it.
  void look_for_target(const estimation::Estimate& e);
  void pick_step(const estimation::Estimate& e);
  void start_pick(const estimation::Estimate& e);
  void end_pick(mission::State to);
  void command_magnet(bool on);
  // Delivery (DROPOFF) and the trial's end.
  void start_delivery(const estimation::Estimate& e);
  void delivery_step(const estimation::Estimate& e);
  void report_drop(const delivery::Dropped& d);
  void publish_drop_report(std::int8_t event, const Eigen::Vector3d& at);
  void watch_held_disc(Time now);
  void end_of_pass();
  void fly_next_pass(const estimation::Estimate& e);
  void watch_trial_time(const estimation::Estimate& e);
  double return_time_s(const Eigen::Vector3d& p) const;

  hal::Hal& hal_;
  Executor& executor_;
  LocalFrame frame_;
  AgentConfig config_;
  estimation::EstimatorNode estimator_;
  navigation::Navigator navigator_;
  control::TrackingController controller_;
  control::CollisionAvoidance avoidance_;
  mission::MissionMachine machine_;
  fleet::GroundLink link_;
  HeartbeatNode heartbeat_;
  Publisher<aerie_msgs::odometry_t> odometry_pub_;
  Publisher<aerie_msgs::agent_status_t> status_pub_;
  LeaseClient lease_;
  delivery::Delivery delivery_;
  Publisher<aerie_msgs::object_report_t> drop_report_pub_;
  landing::PlatformLanding landing_;

  std::optional<aerie_msgs::mission_t> mission_;
  bool path_stale_ = false;  // a new mission arrived since the path was last given
  std::string detail_;
  std::optional<Time> explore_started_, explore_finished_, last_control_;
  std::optional<Time> low_battery_since_, slow_since_;
  std::optional<navigation::Setpoint> last_setpoint_;
  std::optional<hal::GnssFix> last_fix_;
  std::optional<hal::ImuSample> last_imu_;
  double battery_voltage_ = 0;  // [V] loaded
  double battery_ocv_ = 0;      // [V] open-circuit estimate
  double takeoff_z_ = 0;        // [m] [enu] standing height at the launch point
  bool land_here_ = false;      // operator LAND: descend where it is
  bool preflight_passed_ = false;
  bool gripper_contact_ = false, magnet_on_ = false;
  pickup::ObjectSearch search_;
  std::optional<pickup::Servo> servo_;
  std::optional<int> target_;
  std::map<int, int> attempts_;  // track id -> PICKUPs
  PickCounts picks_;
  tracking::Track target_track_;      // the target as last tracked
  bool tracks_changed_ = false;       // the tracker took a frame since the last target search
  std::optional<Time> held_since_;    // magnet on and Hall contact since
  bool held_in_dropoff_ = false;      // ... seen during this delivery
  std::optional<Time> unheld_since_;  // ... and missing since
  std::optional<Time> trial_started_;
  std::optional<Eigen::Vector3d> left_path_at_;  // [m] [enu] where EXPLORE was last left
  int passes_ = 0;                               // passes over the region begun since START
  bool reversed_ = false;                        // the current pass flies the waypoints backwards
  int delivered_box_ = 0, dropped_zone_ = 0;
  control::LoopTiming control_timing_;
  Subscription odometry_sub_;
  TimerHandle control_timer_, odometry_timer_, status_timer_;
};

}  // namespace aerie
