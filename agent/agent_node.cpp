#include "agent/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/enum_names.hpp"

namespace aerie {

namespace {

using S = aerie_msgs::mission_state_t;
using mission::Event;

bool airborne(mission::State s) { return s != S::IDLE && s != S::LANDED; }

bool lands_on_platform(const std::optional<aerie_msgs::mission_t>& m) {
  return m && m->task == aerie_msgs::mission_t::TASK_LAND_ON_PLATFORM;
}

bool finite(const aerie_msgs::vec3_t& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Eigen::Vector3d vec(const aerie_msgs::vec3_t& v) { return {v.x, v.y, v.z}; }

aerie_msgs::vec3_t msg_vec(const Eigen::Vector3d& v) {
  aerie_msgs::vec3_t m{};
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

Time time_of(double seconds) { return Time{} + from_seconds(seconds); }

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

// The delivery's time estimates use the navigator's speed and acceleration; a MAV is held off a
// ring waypoint within the collision avoidance's planned clearance, slower than the navigator's
// arrival speed.
delivery::DeliveryConfig with_navigation(delivery::DeliveryConfig d, const AgentConfig& a) {
  d.speed_mps = a.navigation.speed;
  d.acceleration_mps2 = a.navigation.acceleration;
  d.held_off_speed_mps = a.navigation.arrival_speed;
  d.held_off_radius_m = a.avoidance.min_distance + a.avoidance.margin;
  return d;
}

}  // namespace

AgentNode::AgentNode(hal::Hal& hal, Bus& bus, Executor& executor, LocalFrame frame,
                     const Signer& signer, Verifier& verifier, AgentConfig config)
    : hal_(hal),
      executor_(executor),
      frame_(std::move(frame)),
      config_(std::move(config)),
      estimator_(hal, executor, frame_, config_.estimator),
      navigator_(config_.navigation),
      controller_(config_.control),
      avoidance_(config_.avoidance),
      link_(bus, executor, hal, config_.id, signer, verifier, config_.link),
      heartbeat_(bus, executor, signer, aerie_msgs::heartbeat_t::ROLE_AGENT),
      odometry_pub_(bus, executor, std::string(channels::kOdometry), config_.id, &signer),
      status_pub_(bus, executor, std::string(channels::kAgentStatus), config_.id, &signer),
      lease_(bus, executor, config_.id, signer, verifier, config_.lease),
      delivery_(with_navigation(config_.delivery, config_), config_.id, lease_, navigator_),
      drop_report_pub_(bus, executor, std::string(channels::kObjectReport), config_.id, &signer),
      landing_(hal, executor, config_.platform, [this] { return estimator_.latest(); }),
      search_(hal, bus, executor, config_.id, signer, verifier, config_.perception, config_.objects,
              [this] { return estimator_.latest(); }) {
  if (!(config_.trial.duration > Duration::zero()) || config_.trial.max_passes < 0)
    throw std::invalid_argument("agent: trial duration must be positive, max passes >= 0");
  search_.on_tracks = [this] { tracks_changed_ = true; };
  delivery_.release = [this] { hal_.set_magnet(false); };
  estimator_.on_gnss = [this](const hal::GnssFix& g) { last_fix_ = g; };
  estimator_.on_imu = [this](const hal::ImuSample& s) { last_imu_ = s; };
  hal_.on_battery([this](const hal::BatterySample& b) { battery(b); });
  hal_.on_gripper([this](const hal::GripperState& g) {
    gripper_contact_ = g.contact;
    magnet_on_ = g.magnet_on;
  });
  machine_.on_enter = [this](mission::State from, mission::State to, Event e) {
    enter(from, to, e);
  };
  link_.on_mission = [this](const aerie_msgs::mission_t& m) { return accept_mission(m); };
  link_.on_command = [this](std::int8_t kind) { return accept_command(kind); };
  link_.on_fallback = [this](bool on) {
    if (on && state() == S::PAUSE) {
      spdlog::warn("agent {}: paused without a ground station; resuming the mission", config_.id);
      fire(Event::kResume);
    }
    if (!on) publish_status();
  };
  // The other agents' odometry, verified (its own comes back too and is not worth verifying).
  odometry_sub_ = subscribe<aerie_msgs::odometry_t>(
      bus, std::string(channels::kOdometry),
      [this, &verifier](const aerie_msgs::odometry_t& o, std::string_view channel) {
        if (o.header.sender == config_.id) return;
        const Verification v = verifier.verify(o, channel, executor_.now());
        if (!v.ok()) {
          spdlog::warn("rejected {}", v.reason);
          return;
        }
        if (!finite(o.position) || !finite(o.velocity)) return;
        avoidance_.observe(o.agent_id, from_utime(o.header.utime), vec(o.position),
                           vec(o.velocity));
      });
  control_timer_ = executor_.every(config_.control_period, [this] { control_step(); });
  odometry_timer_ = executor_.every(config_.odometry_period, [this] { publish_odometry(); });
  status_timer_ = executor_.every(config_.status_period, [this] { publish_status(); });
}

AgentNode::~AgentNode() {
  hal_.on_battery({});
  hal_.on_gripper({});
}

std::string AgentNode::accept_mission(const aerie_msgs::mission_t& m) {
  const Geodetic& o = frame_.origin();
  if (std::abs(m.arena.origin_latitude - o.latitude_deg) > config_.origin_tolerance_deg ||
      std::abs(m.arena.origin_longitude - o.longitude_deg) > config_.origin_tolerance_deg ||
      std::abs(m.arena.origin_height - o.height_m) > config_.origin_height_tolerance_m)
    return fmt::format(
        "arena origin ({:.7f}, {:.7f}, {:.2f}) is not the agent's frame origin ({:.7f}, {:.7f}, "
        "{:.2f})",
        m.arena.origin_latitude, m.arena.origin_longitude, m.arena.origin_height, o.latitude_deg,
        o.longitude_deg, o.height_m);
  if (m.num_waypoints < 1) return "mission has no waypoints";
  if (m.start_index < 0 || m.start_index > m.num_waypoints)
    return fmt::format("start_index {} outside 0..{}", m.start_index, m.num_waypoints);
  if (!std::isfinite(m.altitude) || m.altitude <= 0)
    return fmt::format("altitude {} m is not a positive height", m.altitude);
  if (!finite(m.launch)) return "launch point is not finite";
  for (int i = 0; i < m.num_waypoints; ++i) {
    const aerie_msgs::waypoint_t& w = m.waypoints[static_cast<std::size_t>(i)];
    if (!finite(w.position) || !(w.speed >= 0) || std::isinf(w.yaw))
      return fmt::format("waypoint {} is not finite (or has a negative speed)", i);
  }
  if (mission_ && m.mission_id < mission_->mission_id)
    return fmt::format("mission {} is older than mission {} on board", m.mission_id,
                       mission_->mission_id);
  if (state() == S::RETURN || state() == S::LAND || state() == S::ABORT)
    return "not exploring any more (" + mission::state_name(state()) + ")";
  mission_ = m;
  path_stale_ = true;
  if (state() == S::EXPLORE && estimator_.latest()) fly_mission_path(*estimator_.latest(), false);
  return {};
}

std::string AgentNode::accept_command(std::int8_t kind) {
  using K = aerie_msgs::command_kind_t;
  Event e{};
  switch (kind) {
    case K::START:
      if (!mission_) return "no mission on board";
      if (state() == S::IDLE || state() == S::LANDED) {
        if (low_battery_since_)
          return fmt::format("battery low ({:.2f} V): not taking off", battery_voltage_);
        if (config_.require_preflight) {
          const estimation::PreflightResult r = estimator_.preflight(config_.preflight);
          if (!r.ok) return "pre-flight check: " + r.reason;
        }
        preflight_passed_ = true;
      }
      e = Event::kStart;
      break;
    case K::PAUSE:
      e = Event::kPause;
      break;
    case K::RESUME:
      e = Event::kResume;
      break;
    case K::ABORT:
      e = Event::kAbort;
      break;
    case K::LAND:
      e = Event::kLand;
      break;
    case K::RETURN_TO_LAUNCH:
      e = Event::kReturn;
      break;
    default:
      return fmt::format("unknown command kind {}", kind);
  }
  if (!estimator_.latest()) return "no state estimate yet";
  return fire(e) ? std::string() : machine_.refusal();
}

bool AgentNode::fire(Event e) {
  if (machine_.handle(e)) return true;
  detail_ = machine_.refusal();
  spdlog::warn("agent {}: {}", config_.id, detail_);
  return false;
}

void AgentNode::enter(mission::State from, mission::State to, Event e) {
  spdlog::info("agent {}: {} -> {} on {}", config_.id, mission::state_name(from),
               mission::state_name(to), name_of(e));
  const Time now = executor_.now();
  // Transitions are only fired with an estimate (commands check it, the rest come from the
  // control step).
  const estimation::Estimate& est = *estimator_.latest();
  const Eigen::Vector3d p = est.position;
  const double yaw = yaw_of(est.orientation);
  if (from == S::PICKUP && to != S::PICKUP) end_pick(to);
  if (from == S::DROPOFF) delivery_.stop();
  if (from == S::EXPLORE && to != S::EXPLORE) left_path_at_ = p;
  // Challenge 1: the landing task looks for the platform from the take-off on (it flies from
  // EXPLORE on).
  if (to != S::EXPLORE && !(to == S::TAKEOFF && lands_on_platform(mission_))) landing_.stop();
  // Frames are looked at while exploring (full resolution) and picking (quarter).
  search_.set_active(
      (to == S::EXPLORE && !lands_on_platform(mission_)) || to == S::PICKUP,
      to == S::PICKUP ? perception::Resolution::kQuarter : perception::Resolution::kFull);
  switch (to) {
    case S::TAKEOFF:
      if (from == S::IDLE || from == S::LANDED) {
        trial_started_ = now;
        passes_ = 0;
        takeoff_z_ = p.z();
        controller_.reset();
        if (!hal_.arm(true)) {
          detail_ = "the autopilot refused to arm";
          spdlog::error("agent {}: {}", config_.id, detail_);
        }
      }
      if (lands_on_platform(mission_)) {
        navigator_.takeoff(now, p, mission_->altitude, yaw, config_.platform.task.climb_speed_mps);
        if (!landing_.active()) start_platform_landing();
        break;
      }
      navigator_.takeoff(now, p, mission_->altitude, yaw);
      break;
    case S::EXPLORE:
      if (!explore_started_) explore_started_ = now;
      if (lands_on_platform(mission_)) {
        if (!landing_.active()) start_platform_landing();
        break;
      }
      if (e == Event::kPassDone) {
        fly_next_pass(est);
        break;
      }
      if (from == S::TAKEOFF) passes_ = 1;
      fly_mission_path(est, from != S::TAKEOFF);
      break;
    case S::PICKUP:
      navigator_.hold(now, p);
      start_pick(est);
      break;
    case S::DROPOFF:
      start_delivery(est);
      break;
    case S::PAUSE:
      navigator_.hold(now, p);
      break;
    case S::ABORT:
      navigator_.go_to(now, p, {p.x(), p.y(), std::max(p.z(), config_.safe_altitude_m)});
      break;
    case S::RETURN: {
      // At the exploration altitude at least: a MAV low over the drop box climbs first.
      const Eigen::Vector3d home = vec(mission_->launch);
      navigator_.go_to(now, p, {home.x(), home.y(), std::max(p.z(), mission_->altitude)});
      break;
    }
    case S::LAND: {
      land_here_ = e == Event::kLand;
      const Eigen::Vector3d home = vec(mission_->launch);
      const double z = takeoff_z_ - config_.landing.below_takeoff_m;
      const Eigen::Vector3d at =
          land_here_ ? Eigen::Vector3d(p.x(), p.y(), z) : Eigen::Vector3d(home.x(), home.y(), z);
      navigator_.land(now, p, at);
      slow_since_.reset();
      break;
    }
    case S::LANDED:
      hal_.arm(false);
      break;
    default:
      break;
  }
  publish_status();
}

void AgentNode::start_platform_landing() {
  landing_.start(Eigen::Vector2d(mission_->track_centre[0], mission_->track_centre[1]),
                 mission_->track_heading_deg);
}

void AgentNode::fly_mission_path(const estimation::Estimate& e, bool resume) {
  const Time now = executor_.now();
  if (resume && !path_stale_) {
    navigator_.resume(now, e.position);
    return;
  }
  std::vector<navigation::PathWaypoint> path;
  path.reserve(mission_->waypoints.size());
  for (const aerie_msgs::waypoint_t& w : mission_->waypoints)
    path.push_back({vec(w.position), w.yaw, w.speed});
  navigator_.fly_path(now, e.position, std::move(path),
                      static_cast<std::size_t>(mission_->start_index));
  path_stale_ = false;
  reversed_ = false;
}

void AgentNode::control_step() {
  control_timing_.tick(control::LoopTiming::Clock::now());
  const auto& est = estimator_.latest();
  if (!est) return;
  const Time now = executor_.now();
  const double dt =
      last_control_ ? to_seconds(now - *last_control_) : to_seconds(config_.control_period);
  last_control_ = now;
  if (!airborne(state())) {
    last_setpoint_.reset();
    return;
  }
  navigator_.update(now, est->position, est->velocity);
  check_progress(*est);
  if (!airborne(state()) || !hal_.armed()) return;
  // The reference at now and at every step of the controller's horizon.
  std::vector<navigation::Setpoint> planned =
      state() == S::PICKUP && servo_ && !servo_->horizon().empty()
          ? servo_->horizon()
          : navigator_.horizon(now, from_seconds(config_.control.horizon_step_s),
                               controller_.steps() + 1);
  if (state() == S::EXPLORE)
    if (std::vector<navigation::Setpoint> l = landing_.horizon(
            now, from_seconds(config_.control.horizon_step_s), controller_.steps() + 1);
        !l.empty())
      planned = std::move(l);
  const std::vector<navigation::Setpoint> reference =
      avoidance_.adjust(now, est->position, est->velocity, planned);
  last_setpoint_ = reference.front();
  hal::AttitudeThrustCommand cmd = controller_.update(*est, reference, std::max(dt, 1e-3));
  if (state() == S::LAND && slow_since_) {
    // Touchdown suspected: level and idle thrust, as an autopilot's land detector spools down
    // (pressing on the ground, the controller's tilt would turn into lift). A MAV still in the
    // air would start falling, clear the suspicion, and the controller takes over again.
    cmd.roll_rad = cmd.pitch_rad = 0;
    cmd.thrust_mps2 = 0;
  }
  hal_.command(cmd);
}

void AgentNode::check_progress(const estimation::Estimate& e) {
  const Time now = executor_.now();
  switch (state()) {
    case S::TAKEOFF:
      if (navigator_.done()) fire(Event::kTakeoffDone);
      break;
    case S::EXPLORE:
      if (landing_.active()) {
        if (landing_.landed() && fire(Event::kPathDone)) fire(Event::kLanded);
        break;
      }
      if (navigator_.done()) end_of_pass();
      if (state() == S::EXPLORE) look_for_target(e);
      break;
    case S::PICKUP:
      pick_step(e);
      break;
    case S::DROPOFF:
      delivery_step(e);
      break;
    case S::RETURN:
      if (navigator_.done()) fire(Event::kArrivedHome);
      break;
    case S::ABORT:
      if (navigator_.done() && navigator_.phase() != navigation::Phase::kHold)
        navigator_.hold(now, e.position);
      break;
    case S::LAND: {
      const LandingConfig& l = config_.landing;
      const bool slow =
          e.velocity.norm() < l.touchdown_speed_mps &&
          navigator_.setpoint(now).position.z() < e.position.z() - l.touchdown_push_m &&
          (navigator_.phase() == navigation::Phase::kLand ||
           navigator_.phase() == navigation::Phase::kLanded);
      if (!slow)
        slow_since_.reset();
      else if (!slow_since_)
        slow_since_ = now;
      if (slow_since_ && now - *slow_since_ >= l.touchdown_for) fire(Event::kLanded);
      break;
    }
    default:
      break;
  }
  if (low_battery_since_ && now - *low_battery_since_ >= config_.low_battery_for &&
      (state() == S::TAKEOFF || state() == S::EXPLORE || state() == S::PAUSE ||
       state() == S::PICKUP || state() == S::DROPOFF || state() == S::ABORT)) {
    spdlog::warn("agent {}: battery low ({:.2f} V), returning", config_.id, battery_voltage_);
    fire(Event::kLowBattery);
  }
  watch_held_disc(now);
  watch_trial_time(e);
}

void AgentNode::look_for_target(const estimation::Estimate& e) {
  if (!config_.targets.enabled || !mission_ || !tracks_changed_) return;
  tracks_changed_ = false;
  pickup::TargetArea area;
  area.regions = mission_->regions;
  area.dropping_zone = mission_->arena.dropping_zone;
  area.dropbox = {mission_->arena.dropbox.x, mission_->arena.dropbox.y};
  const std::optional<int> id = pickup::choose_target(
      search_.tracks(), e.position, to_seconds(executor_.now().time_since_epoch()), area, attempts_,
      search_.taken(), config_.targets);
  if (!id) return;
  target_ = id;
  fire(Event::kObjectSeen);
}

void AgentNode::start_pick(const estimation::Estimate& e) {
  const tracking::Track* t = target_ ? search_.track(*target_) : nullptr;
  if (t == nullptr) return;  // pick_step gives up at once
  ++attempts_[*target_];
  ++picks_.attempts;
  target_track_ = *t;
  servo_.emplace(config_.servo, mission_->altitude, executor_.now(), e);
  search_.report(aerie_msgs::object_report_t::PICKUP_ATTEMPT, *t);
  spdlog::info("agent {}: picking track {} ({}) at ({:.2f}, {:.2f}), attempt {}", config_.id, t->id,
               t->moving ? "moving" : "static", t->position().x(), t->position().y(),
               attempts_[*target_]);
}

void AgentNode::pick_step(const estimation::Estimate& e) {
  if (!servo_) {
    detail_ = "pick: no target track";
    fire(Event::kPickFailed);
    return;
  }
  const Time now = executor_.now();
  std::optional<pickup::ServoTarget> target;
  // A moving disc's track can end and start again under a new id (a jump beyond the tracker's
  // gate): the pick carries on with its successor.
  if (const std::optional<int> next = pickup::reacquire(
          search_.tracks(), target_track_, to_seconds(now.time_since_epoch()), config_.targets)) {
    spdlog::info("agent {}: target track {} carries on as track {}", config_.id, target_track_.id,
                 *next);
    target_ = next;
  }
  // A track that ended is followed on its last state until the servo's lost_after.
  if (const tracking::Track* t = search_.track(*target_)) target_track_ = *t;
  if (target_track_.id == *target_)
    target = pickup::ServoTarget{target_track_.position(), target_track_.velocity(),
                                 time_of(target_track_.stamp_s), time_of(target_track_.seen_s)};
  servo_->update(now, e, target, gripper_contact_, from_seconds(config_.control.horizon_step_s),
                 controller_.steps() + 1);
  command_magnet(servo_->magnet());
  using R = aerie_msgs::object_report_t;
  if (servo_->phase() == pickup::ServoPhase::kPicked) {
    ++picks_.picked;
    search_.report(R::PICKED, target_track_);
    fire(Event::kPicked);
  } else if (servo_->phase() == pickup::ServoPhase::kFailed) {
    ++picks_.failed;
    detail_ = "pick failed: " + servo_->reason();
    spdlog::info("agent {}: {} (track {})", config_.id, detail_, target_track_.id);
    search_.report(R::LOST, target_track_);
    fire(Event::kPickFailed);
  }
}

void AgentNode::end_pick(mission::State to) {
  if (servo_ && servo_->touched()) ++picks_.touched;
  // Whatever ends the pick, a disc not held is let go; a held one stays (DROPOFF, or home).
  if (to != S::DROPOFF && !carrying()) command_magnet(false);
  servo_.reset();
  target_.reset();
}

void AgentNode::command_magnet(bool on) {
  if (on != magnet_on_) hal_.set_magnet(on);
}

void AgentNode::battery(const hal::BatterySample& b) {
  battery_voltage_ = b.voltage_v;
  // The open-circuit voltage (the loaded voltage plus the internal drop) follows the charge;
  // the loaded voltage alone would recover at every landing.
  battery_ocv_ = b.voltage_v + b.current_a * config_.battery_resistance_ohm;
  const double per_cell = battery_ocv_ / std::max(config_.battery_cells, 1);
  const double remaining = std::clamp(
      (per_cell - config_.cell_empty_v) / (config_.cell_full_v - config_.cell_empty_v), 0.0, 1.0);
  if (remaining >= config_.low_battery_remaining)
    low_battery_since_.reset();
  else if (!low_battery_since_)
    low_battery_since_ = executor_.now();
}

void AgentNode::publish_odometry() {
  const auto& est = estimator_.latest();
  if (!est) return;
  aerie_msgs::odometry_t o{};
  o.agent_id = config_.id;
  o.position = msg_vec(est->position);
  o.velocity = msg_vec(est->velocity);
  o.orientation[0] = est->orientation.w();
  o.orientation[1] = est->orientation.x();
  o.orientation[2] = est->orientation.y();
  o.orientation[3] = est->orientation.z();
  if (last_imu_) o.angular_velocity = msg_vec(last_imu_->gyro - est->gyro_bias);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.pose_covariance[r * 6 + c] = est->position_cov(r, c);
  odometry_pub_.publish(o);
}

void AgentNode::publish_status() {
  using H = aerie_msgs::estimator_health_t;
  aerie_msgs::agent_status_t s{};
  s.agent_id = config_.id;
  s.mission_state.value = state();
  s.mission_id = mission_ ? mission_->mission_id : 0;
  s.battery_voltage = battery_voltage_;
  const double per_cell = battery_ocv_ / std::max(config_.battery_cells, 1);
  s.battery_remaining = std::clamp(
      (per_cell - config_.cell_empty_v) / (config_.cell_full_v - config_.cell_empty_v), 0.0, 1.0);
  s.rtk_fix.value = static_cast<std::int8_t>(last_fix_ ? last_fix_->fix : hal::FixType::kNone);
  s.rtk_satellites = static_cast<std::int16_t>(last_fix_ ? last_fix_->satellites : 0);
  s.rtk_correction_age = link_.correction_age_s();
  if (!estimator_.latest())
    s.estimator_health.value = H::INITIALIZING;
  else if (!preflight_passed_ && !airborne(state()) && !estimator_.preflight(config_.preflight).ok)
    s.estimator_health.value = H::INITIALIZING;
  else if (last_fix_ && last_fix_->fix == hal::FixType::kFixed)
    s.estimator_health.value = H::OK;
  else
    s.estimator_health.value = H::DEGRADED;
  // The first pass's progress (what the ground station re-plans from); later passes count as
  // the region covered.
  if (mission_)
    s.waypoint_index = static_cast<std::int32_t>(
        passes_ > 1        ? static_cast<std::size_t>(mission_->num_waypoints)
        : explore_started_ ? navigator_.waypoint_index()
                           : static_cast<std::size_t>(mission_->start_index));
  s.waypoint_count = mission_ ? mission_->num_waypoints : 0;
  s.objects_carried = static_cast<std::int16_t>(magnet_on_ && gripper_contact_ ? 1 : 0);
  s.objects_delivered = static_cast<std::int16_t>(delivered_box_ + dropped_zone_);
  s.autonomous_fallback = link_.fallback() && link_.ever_heard();
  s.detail = detail_;
  status_pub_.publish(s);
}

// Delivery and the trial's end -------------------------------------------------------------

void AgentNode::start_delivery(const estimation::Estimate& e) {
  const Time now = executor_.now();
  // Back to where the exploration path was left; EXPLORE resumes from there towards the
  // waypoint the navigator remembers, so no part of the sweep is skipped.
  Eigen::Vector3d resume_to = left_path_at_ ? *left_path_at_ : e.position;
  resume_to.z() = std::max(resume_to.z(), mission_->altitude);
  held_in_dropoff_ = false;
  unheld_since_.reset();
  try {
    delivery::DropSite site = delivery::drop_site(mission_->arena);
    site.ground_z = mission_->launch.z;  // the ground of the arena
    delivery_.start(now, e.position, site, std::max(e.position.z(), mission_->altitude), resume_to);
  } catch (const std::invalid_argument& x) {
    detail_ = std::string("cannot deliver: ") + x.what();
    spdlog::error("agent {}: {}", config_.id, detail_);
    navigator_.hold(now, e.position);
  }
}

void AgentNode::delivery_step(const estimation::Estimate& e) {
  const Time now = executor_.now();
  // A disc lost in transport: the Hall sensors saw it during this delivery, then stopped (the
  // sensors can miss a disc held off centre, so a delivery that never saw contact goes on).
  if (!delivery_.released()) {
    if (held_since_) {
      held_in_dropoff_ = true;
      unheld_since_.reset();
    } else if (held_in_dropoff_) {
      if (!unheld_since_) unheld_since_ = now;
      if (now - *unheld_since_ >= config_.held_confirm) {
        spdlog::warn("agent {}: the disc was lost on the way to the drop", config_.id);
        delivery_.stop();
        publish_drop_report(aerie_msgs::object_report_t::LOST, e.position);
        fire(Event::kDropped);
        return;
      }
    }
  }
  const std::optional<delivery::Dropped> d =
      delivery_.update(now, e.position, e.velocity, link_.fallback());
  if (!d) return;
  report_drop(*d);
  fire(Event::kDropped);
}

void AgentNode::report_drop(const delivery::Dropped& d) {
  using R = aerie_msgs::object_report_t;
  const bool box = d.target == delivery::Target::kDropBox;
  (box ? delivered_box_ : dropped_zone_) += 1;
  spdlog::info("agent {}: disc released {} at ({:.2f}, {:.2f}){}", config_.id,
               box ? "into the drop box" : "in the dropping zone", d.position.x(), d.position.y(),
               box ? fmt::format(" under lease {}", d.fencing_token) : std::string());
  publish_drop_report(box ? R::DELIVERED : R::DROPPED_IN_ZONE, d.position);
}

void AgentNode::publish_drop_report(std::int8_t event, const Eigen::Vector3d& at) {
  aerie_msgs::object_report_t r{};
  r.agent_id = config_.id;
  r.event = event;
  r.track_id = 0;  // the carried disc's track and colour are perception's
  r.color.value = aerie_msgs::object_color_t::UNKNOWN;
  r.position = msg_vec(at);
  r.position_variance = 0;
  r.confidence = 1;
  drop_report_pub_.publish(r);
}

void AgentNode::watch_held_disc(Time now) {
  if (!(magnet_on_ && gripper_contact_)) {
    held_since_.reset();
    return;
  }
  if (!held_since_) held_since_ = now;
  if (state() == S::EXPLORE && now - *held_since_ >= config_.held_confirm) {
    spdlog::info("agent {}: a disc is held while exploring: delivering it", config_.id);
    fire(Event::kPicked);
  }
}

void AgentNode::end_of_pass() {
  const Time now = executor_.now();
  if (!explore_finished_) explore_finished_ = now;
  if (config_.trial.max_passes > 0 && passes_ >= config_.trial.max_passes) {
    fire(Event::kPathDone);
    return;
  }
  fire(Event::kPassDone);
}

void AgentNode::fly_next_pass(const estimation::Estimate& e) {
  ++passes_;
  reversed_ = !reversed_;
  std::vector<navigation::PathWaypoint> path;
  path.reserve(mission_->waypoints.size());
  for (const aerie_msgs::waypoint_t& w : mission_->waypoints)
    path.push_back({vec(w.position), w.yaw, w.speed});
  if (reversed_) std::reverse(path.begin(), path.end());
  spdlog::info("agent {}: pass {} over the region{}", config_.id, passes_,
               reversed_ ? " (backwards)" : "");
  navigator_.fly_path(executor_.now(), e.position, std::move(path), 0);
}

double AgentNode::return_time_s(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d home = vec(mission_->launch);
  const double cruise_z = std::max(p.z(), mission_->altitude);
  const delivery::DeliveryConfig d = with_navigation(config_.delivery, config_);
  const double home_leg =
      delivery::leg_time_s(std::hypot((home - p).head<2>().norm(), cruise_z - p.z()), d);
  const double descent = std::max(cruise_z - takeoff_z_, 0.0) / config_.navigation.descent_speed;
  return home_leg + descent + to_seconds(config_.landing.touchdown_for) +
         to_seconds(config_.trial.return_margin);
}

void AgentNode::watch_trial_time(const estimation::Estimate& e) {
  const mission::State s = state();
  if (!trial_started_ || !mission_ || !airborne(s) || s == S::RETURN || s == S::LAND) return;
  const Time now = executor_.now();
  const double home_s = return_time_s(e.position);
  if (now + from_seconds(home_s) < *trial_started_ + config_.trial.duration) return;
  spdlog::info("agent {}: {:.0f} s of the trial left, {:.0f} s needed to be home: returning",
               config_.id, to_seconds(*trial_started_ + config_.trial.duration - now), home_s);
  fire(Event::kTimeUp);
}

}  // namespace aerie
