#include "sim/world.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "protocol/constants.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::sim {

using K = aerie_msgs::sim_event_kind_t;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSmallTop = 0.05;  // [m] height of a small disc's top face
constexpr double kLargeTop = 0.15;  // [m] height of a large object's top face

double wrap_pi(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

Eigen::Quaterniond MavState::orientation() const {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// --- figure eight -------------------------------------------------------------------------

FigureEight::FigureEight(double radius, double centre_distance, const Eigen::Vector2d& centre,
                         double heading_rad)
    : r_(radius), centre_(centre) {
  rot_ << std::cos(heading_rad), -std::sin(heading_rad), std::sin(heading_rad),
      std::cos(heading_rad);
  d_ = centre_distance / 2;
  alpha_ = std::asin(r_ / d_);
  l_ = std::sqrt(d_ * d_ - r_ * r_);  // origin to a tangent point
  arc_ = r_ * (kPi + 2 * alpha_);
  length_ = 4 * l_ + 2 * arc_;
}

// Lap: straight through the origin along u = (cos a, sin a) from -l u to l u; clockwise around
// the east circle; straight along -w (w = (cos a, -sin a)) from l w to -l w; counter-clockwise
// around the west circle back to -l u.
Eigen::Vector2d FigureEight::point(double s, Eigen::Vector2d* tangent) const {
  s = std::fmod(s, length_);
  if (s < 0) s += length_;
  const Eigen::Vector2d u(std::cos(alpha_), std::sin(alpha_));
  const Eigen::Vector2d w(std::cos(alpha_), -std::sin(alpha_));
  Eigen::Vector2d p, t;
  if (s < 2 * l_) {
    p = -l_ * u + s * u;
    t = u;
  } else if ((s -= 2 * l_) < arc_) {
    const double th = kPi / 2 + alpha_ - s / r_;
    p = Eigen::Vector2d(d_, 0) + r_ * Eigen::Vector2d(std::cos(th), std::sin(th));
    t = Eigen::Vector2d(std::sin(th), -std::cos(th));
  } else if ((s -= arc_) < 2 * l_) {
    p = l_ * w - s * w;
    t = -w;
  } else {
    s -= 2 * l_;
    const double th = kPi / 2 - alpha_ + s / r_;
    p = Eigen::Vector2d(-d_, 0) + r_ * Eigen::Vector2d(std::cos(th), std::sin(th));
    t = Eigen::Vector2d(-std::sin(th), std::cos(th));
  }
  if (tangent != nullptr) *tangent = rot_ * t;
  return rot_ * p + centre_;
}

double FigureEight::distance_to(const Eigen::Vector2d& p_enu) const {
  const Eigen::Vector2d p = rot_.transpose() * (p_enu - centre_);
  auto seg = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
    const Eigen::Vector2d ab = b - a;
    const double k = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + k * ab - q).norm();
  };
  const Eigen::Vector2d u(std::cos(alpha_), std::sin(alpha_));
  const Eigen::Vector2d w(std::cos(alpha_), -std::sin(alpha_));
  double best = std::min(seg(-l_ * u, l_ * u, p), seg(-l_ * w, l_ * w, p));
  for (double cx : {d_, -d_}) {
    const Eigen::Vector2d c(cx, 0);
    const Eigen::Vector2d q = p - c;
    // The arc covers every direction except the wedge facing the origin (|angle| < pi/2 - a
    // measured from the direction to the origin).
    const double toward = std::atan2(q.y(), cx > 0 ? -q.x() : q.x());
    if (std::abs(toward) >= kPi / 2 - alpha_) best = std::min(best, std::abs(q.norm() - r_));
  }
  return best;
}

double schedule_distance(const std::vector<SpeedStep>& schedule, double t_s) {
  double s = 0, t0 = 0, v = 0;
  for (const SpeedStep& st : schedule) {
    v = st.speed_mps;
    if (t_s <= st.until_s) return s + v * (t_s - t0);
    s += v * (st.until_s - t0);
    t0 = st.until_s;
  }
  return s + v * (t_s - t0);
}

double schedule_speed(const std::vector<SpeedStep>& schedule, double t_s) {
  for (const SpeedStep& st : schedule)
    if (t_s < st.until_s) return st.speed_mps;
  return schedule.empty() ? 0 : schedule.back().speed_mps;
}

// --- world ---------------------------------------------------------------------------------

World::World(Scenario scenario)
    : scenario_(std::move(scenario)),
      frame_(scenario_.origin),
      figure_eight_(scenario_.platform.radius_m, scenario_.platform.centre_distance_m,
                    scenario_.platform.centre_m, scenario_.platform.heading_deg * kPi / 180),
      wind_rng_(hal::derive_seed(scenario_.seed, 1)),
      object_rng_(hal::derive_seed(scenario_.seed, 2)) {
  period_ = from_seconds(1.0 / scenario_.physics_rate_hz);
  const MavModel& mm = scenario_.mav;
  for (const MavStart& st : scenario_.mavs) {
    MavState m;
    m.id = st.id;
    m.position = st.position;
    m.yaw = st.yaw_deg * kPi / 180;
    m.charge_ah = scenario_.battery.capacity_ah * scenario_.battery.initial_charge;
    const double ground = ground_height(m.position.head<2>()) + mm.leg_height_m;
    m.on_ground = m.position.z() <= ground + 1e-9;
    if (m.on_ground) m.position.z() = ground;
    mavs_.push_back(m);
  }
  in_contact_.assign(mavs_.size(), std::vector<bool>(mavs_.size(), false));
  contact_.assign(mavs_.size(), Contact{});
  hall_.assign(mavs_.size(), false);
  if (scenario_.objects.enabled) place_objects();
  if (scenario_.platform.enabled) {
    platform_ = PlatformState{};
    platform_->start_s = scenario_.platform.start_s;
    if (scenario_.platform.random_start) {
      std::mt19937_64 start_rng(hal::derive_seed(scenario_.seed, 4));
      platform_->start_s =
          std::uniform_real_distribution<double>(0, figure_eight_.length())(start_rng);
    }
    step_objects(0);
  }
  // The battery's voltage before the first step.
  for (MavState& m : mavs_) step_mav(m, 0);
}

MavState* World::mav(int id) {
  for (MavState& m : mavs_)
    if (m.id == id) return &m;
  return nullptr;
}

void World::place_objects() {
  const Objects& o = scenario_.objects;
  const double hx = scenario_.arena_size_m.x() / 2 - o.margin_m;
  const double hy = scenario_.arena_size_m.y() / 2 - o.margin_m;
  if (hx <= 0 || hy <= 0) throw std::invalid_argument("objects.margin_m leaves no arena");
  std::uniform_real_distribution<double> ux(-hx, hx), uy(-hy, hy), uh(-kPi, kPi);
  std::uniform_real_distribution<double> us(o.moving_speed_min_mps, o.moving_speed_max_mps);
  auto free_spot = [&](double clearance) {
    for (int attempt = 0; attempt < 10000; ++attempt) {
      const Eigen::Vector2d p(ux(object_rng_), uy(object_rng_));
      if ((p - o.dropbox).norm() < o.margin_m + o.dropbox_size_m) continue;
      bool clear = true;
      for (const ObjectState& other : objects_)
        if (other.kind != aerie_msgs::body_state_t::KIND_DROPBOX &&
            (other.position.head<2>() - p).norm() < clearance)
          clear = false;
      if (clear) return p;
    }
    throw std::invalid_argument("objects: cannot place every object (arena too small)");
  };
  using B = aerie_msgs::body_state_t;
  using C = aerie_msgs::object_color_t;
  int next_id = 101;
  ObjectState box;
  box.id = 100;
  box.kind = B::KIND_DROPBOX;
  box.position = Eigen::Vector3d(o.dropbox.x(), o.dropbox.y(), 0);
  box.mass_kg = 0;
  objects_.push_back(box);
  const std::int8_t statics[] = {C::RED, C::GREEN, C::BLUE};
  for (int i = 0; i < o.static_count; ++i) {
    ObjectState s;
    s.id = next_id++;
    s.kind = B::KIND_SMALL_OBJECT;
    s.color = statics[i % 3];
    s.position << free_spot(1.0), kSmallTop;
    s.mass_kg = o.small_mass_kg;
    objects_.push_back(s);
  }
  for (int i = 0; i < o.moving_count; ++i) {
    ObjectState s;
    s.id = next_id++;
    s.kind = B::KIND_SMALL_OBJECT;
    s.color = C::YELLOW;
    s.position << free_spot(1.0), kSmallTop;
    s.moving = true;
    s.heading = uh(object_rng_);
    s.speed = us(object_rng_);
    s.mass_kg = o.small_mass_kg;
    objects_.push_back(s);
  }
  for (int i = 0; i < o.large_count; ++i) {
    ObjectState s;
    s.id = next_id++;
    s.kind = B::KIND_LARGE_OBJECT;
    s.color = C::ORANGE;
    s.position << free_spot(2.5), kLargeTop;
    s.heading = uh(object_rng_);
    s.mass_kg = o.large_mass_kg;
    objects_.push_back(s);
  }
  // Plates and paint from a generator of their own, so the layout does not depend on them.
  std::mt19937_64 plate_rng(hal::derive_seed(scenario_.seed, 3));
  std::uniform_real_distribution<double> unit(0, 1), paint(o.paint_min_m, o.paint_max_m);
  for (ObjectState& s : objects_) {
    if (s.kind == B::KIND_DROPBOX) continue;
    const double r = o.plate_tolerance_m * std::sqrt(unit(plate_rng));
    const double a = 2 * kPi * unit(plate_rng);
    if (s.kind == B::KIND_SMALL_OBJECT)
      s.plate_offset = r * Eigen::Vector2d(std::cos(a), std::sin(a));
    s.paint_m = paint(plate_rng);
  }
}

bool World::over_deck(const Eigen::Vector2d& p) const {
  if (!platform_) return false;
  const Eigen::Vector2d d = p - platform_->position.head<2>();
  const double c = std::cos(platform_->heading), s = std::sin(platform_->heading);
  const double along = c * d.x() + s * d.y(), across = -s * d.x() + c * d.y();
  const double half = scenario_.platform.size_m / 2;
  return std::abs(along) <= half && std::abs(across) <= half;
}

double World::ground_height(const Eigen::Vector2d& p) const {
  return over_deck(p) ? platform_->position.z() : 0.0;
}

double World::total_mass(const MavState& m) const {
  double mass = scenario_.mav.mass_kg;
  if (m.carrying >= 0) mass += objects_[static_cast<std::size_t>(m.carrying)].mass_kg;
  return mass;
}

void World::start(Executor& ex, double rate) {
  if (!(rate > 0)) throw std::invalid_argument("world: rate must be positive");
  period_ = from_seconds(1.0 / scenario_.physics_rate_hz);
  const double dt = to_seconds(period_);
  const Duration wall = rate == 1.0 ? period_ : from_seconds(dt / rate);
  timer_ = ex.every(wall, [this, dt] { step(dt); });
}

void World::command(int mav_id, const hal::AttitudeThrustCommand& cmd) {
  if (MavState* m = mav(mav_id)) m->command = cmd;
}

bool World::arm(int mav_id, bool armed) {
  MavState* m = mav(mav_id);
  if (m == nullptr) return false;
  if (armed && (m->crashed || m->charge_ah <= 0)) return false;
  if (m->armed != armed) log({t_, armed ? K::ARMED : K::DISARMED, mav_id, 0, 0, ""});
  m->armed = armed;
  return true;
}

void World::set_magnet(int mav_id, bool on) {
  MavState* m = mav(mav_id);
  if (m == nullptr || m->magnet_on == on) return;
  m->magnet_on = on;
  if (!on && m->carrying >= 0) {
    ObjectState& o = objects_[static_cast<std::size_t>(m->carrying)];
    o.carried_by = 0;
    o.falling = true;
    o.hold_force_n = 0;
    m->carrying = -1;
    log({t_, K::DROP, m->id, o.id, m->position.z(), ""});
  }
}

double circle_overlap_fraction(double r, double R, double d) {
  d = std::abs(d);
  if (d >= r + R) return 0;
  if (d <= R - r) return 1;
  if (d <= r - R) return (R * R) / (r * r);  // the plate is smaller than the face
  const double a = r * r * std::acos(std::clamp((d * d + r * r - R * R) / (2 * d * r), -1.0, 1.0));
  const double b = R * R * std::acos(std::clamp((d * d + R * R - r * r) / (2 * d * R), -1.0, 1.0));
  const double c =
      0.5 * std::sqrt(std::max(0.0, (-d + r + R) * (d + r - R) * (d - r + R) * (d + r + R)));
  return std::clamp((a + b - c) / (kPi * r * r), 0.0, 1.0);
}

Eigen::Vector3d World::pad_position(const MavState& m) const {
  return m.position - m.orientation() * Eigen::Vector3d(0, 0, scenario_.gripper.pad_offset_m);
}

Eigen::Vector3d World::magnet_face(const MavState& m) const {
  const GripperParams& g = scenario_.gripper;
  return m.position - m.orientation() * Eigen::Vector3d(0, 0, g.pad_offset_m + g.shaft_stroke_m);
}

bool World::pad_contact(int mav_id) const {
  for (std::size_t i = 0; i < mavs_.size(); ++i)
    if (mavs_[i].id == mav_id) return hall_[i];
  return false;
}

std::string event_kind_name(EventKind kind) {
  std::string name = constant_name<K>(kind);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

void World::log(Event e) {
  ++event_counts_[e.kind];
  events_.push_back(std::move(e));
  if (on_event) on_event(events_.back());
}

int World::event_count(EventKind kind) const {
  const auto it = event_counts_.find(kind);
  return it != event_counts_.end() ? it->second : 0;
}

void World::write_log(std::ostream& out) const {
  for (const Event& e : events_)
    out << fmt::format("{:.4f} {} {} {} {:.4f} {}\n", e.t_s, event_kind_name(e.kind), e.body,
                       e.other, e.value, e.detail);
}

void World::step(double dt) {
  const double e = std::exp(-dt / scenario_.wind.gust_tau_s);
  if (scenario_.wind.gust_std_mps > 0) {
    std::normal_distribution<double> n(0, 1);
    const double k = scenario_.wind.gust_std_mps * std::sqrt(1 - e * e);
    gust_.x() = gust_.x() * e + k * n(wind_rng_);
    gust_.y() = gust_.y() * e + k * n(wind_rng_);
  }
  t_ += dt;
  ++steps_;
  step_objects(dt);
  for (MavState& m : mavs_) step_mav(m, dt);
  for (MavState& m : mavs_) step_gripper(m, dt);
  check_collisions();
}

void World::step_mav(MavState& m, double dt) {
  const MavModel& mm = scenario_.mav;
  const BatteryModel& bm = scenario_.battery;
  const Eigen::Quaterniond q_before = m.orientation();
  const bool powered = m.armed && !m.crashed && m.charge_ah > 0;

  // Attitude loop (the autopilot): first order towards gain * reference, exact discretisation.
  const double tilt = mm.tilt_max_deg * kPi / 180;
  auto first_order = [dt](double x, double target, double tau) {
    return target + (x - target) * std::exp(-dt / tau);
  };
  if (powered && !m.on_ground) {
    const double rr = std::clamp(m.command.roll_rad, -tilt, tilt);
    const double pr = std::clamp(m.command.pitch_rad, -tilt, tilt);
    m.roll = std::clamp(first_order(m.roll, mm.roll_gain * rr, mm.roll_tau_s), -tilt, tilt);
    m.pitch = std::clamp(first_order(m.pitch, mm.pitch_gain * pr, mm.pitch_tau_s), -tilt, tilt);
    double rate_ref = m.command.yaw_rate_rad_s;
    if (m.command.yaw_rad) rate_ref = mm.yaw_p_gain * wrap_pi(*m.command.yaw_rad - m.yaw);
    rate_ref = std::clamp(rate_ref, -mm.yaw_rate_max, mm.yaw_rate_max);
    m.yaw_rate = first_order(m.yaw_rate, rate_ref, mm.yaw_rate_tau_s);
    m.yaw = wrap_pi(m.yaw + m.yaw_rate * dt);
  } else if (m.on_ground) {
    m.roll = m.pitch = 0;
    m.yaw_rate = 0;
  }

  // Thrust, drag, gravity.
  const double mass = total_mass(m);
  m.thrust_force_n =
      powered ? std::clamp(m.command.thrust_mps2, mm.thrust_min, mm.thrust_max) * mm.mass_kg : 0.0;
  const Eigen::Quaterniond q = m.orientation();
  const Eigen::Vector3d air = m.velocity - wind();
  Eigen::Vector3d a = q * Eigen::Vector3d(0, 0, m.thrust_force_n / mass) -
                      Eigen::Vector3d(0, 0, kG) - mm.drag * air;

  if (dt > 0) {
    // Legs this far below the deck's top as the deck comes under them: they hit its side.
    constexpr double kSideM = 0.05;
    const double surface = ground_height(m.position.head<2>());
    if (m.on_ground && a.z() <= 0) {
      a.setZero();
      if (m.on_deck && platform_) {
        // Standing on the deck: carried rigidly, turning with it.
        const Eigen::Vector3d before = m.position;
        m.position.head<2>() = platform_->position.head<2>() +
                               Eigen::Rotation2Dd(platform_->heading) * m.on_deck->head<2>();
        m.position.z() = platform_->position.z() + mm.leg_height_m;
        m.yaw = wrap_pi(platform_->heading + m.on_deck->z());
        m.velocity = (m.position - before) / dt;
      } else {
        m.velocity.setZero();
        if (!m.crashed && surface + mm.leg_height_m > m.position.z() + kSideM) {
          // The deck drove into a MAV standing on the ground.
          m.crashed = true;
          m.armed = false;
          log({t_, K::CRASH, m.id, 0, platform_->velocity.norm(), "platform_side"});
        }
        m.position.z() = surface + mm.leg_height_m;
      }
    } else {
      if (m.on_ground) log({t_, K::TAKEOFF, m.id, 0, 0, ""});
      m.on_ground = false;
      m.on_deck.reset();
      const double z_before = m.position.z();
      m.velocity += a * dt;
      m.position += m.velocity * dt;
      const bool deck = over_deck(m.position.head<2>());
      const double floor = ground_height(m.position.head<2>()) + mm.leg_height_m;
      if (m.position.z() < floor) {
        // Touchdown: the impact is the speed relative to the surface (the deck's motion
        // included); coming over the deck with the legs below its top is a hit on its side.
        Eigen::Vector3d rel = m.velocity;
        if (deck) rel -= platform_->velocity;
        const double impact = rel.norm();
        const bool side = deck && z_before < floor - kSideM;
        m.position.z() = floor;
        m.velocity = deck ? platform_->velocity : Eigen::Vector3d::Zero();
        m.on_ground = true;
        m.roll = m.pitch = 0;
        if (deck) {
          const Eigen::Vector2d off = Eigen::Rotation2Dd(-platform_->heading) *
                                      (m.position.head<2>() - platform_->position.head<2>());
          m.on_deck = Eigen::Vector3d(off.x(), off.y(), wrap_pi(m.yaw - platform_->heading));
        }
        const char* where = side ? "platform_side" : deck ? "platform" : "ground";
        if (impact > mm.crash_speed_mps || side) {
          m.crashed = true;
          m.armed = false;
          log({t_, K::CRASH, m.id, 0, impact, where});
        } else {
          log({t_, K::LANDED, m.id, 0, impact, where});
        }
      }
    }
    m.accel = a;
    // Body angular velocity from the attitude change over the step.
    const Eigen::AngleAxisd d(q_before.conjugate() * m.orientation());
    m.omega_body = d.axis() * d.angle() / dt;
    if (!std::isfinite(m.omega_body.x())) m.omega_body.setZero();
  }

  // Battery: current from thrust, open-circuit voltage linear in the state of charge.
  m.current_a = bm.idle_current_a + bm.current_coeff * std::pow(m.thrust_force_n, 1.5);
  const bool had_charge = m.charge_ah > 0;
  m.charge_ah = std::max(0.0, m.charge_ah - m.current_a * dt / 3600);
  if (had_charge && m.charge_ah <= 0) log({t_, K::BATTERY_EMPTY, m.id, 0, 0, ""});
  const double soc = m.charge_ah / bm.capacity_ah;
  m.voltage_v = bm.cells * (bm.cell_empty_v + (bm.cell_full_v - bm.cell_empty_v) * soc) -
                m.current_a * bm.internal_resistance_ohm;
}

void World::step_objects(double dt) {
  const double hx = scenario_.arena_size_m.x() / 2, hy = scenario_.arena_size_m.y() / 2;
  for (ObjectState& o : objects_) {
    if (o.carried_by != 0) {
      const MavState* m = mav(o.carried_by);
      o.position = pad_position(*m) + m->orientation() * o.held_offset_body;
      o.velocity = m->velocity;
    } else if (o.falling) {
      o.velocity.z() -= kG * dt;
      o.position += o.velocity * dt;
      const double top =
          o.kind == aerie_msgs::body_state_t::KIND_LARGE_OBJECT ? kLargeTop : kSmallTop;
      const double floor = ground_height(o.position.head<2>()) + top;
      if (o.position.z() <= floor) {
        o.position.z() = floor;
        o.velocity.setZero();
        o.falling = false;
        o.moving = false;
        const std::optional<std::string> place = landing_place(o);
        o.delivered = place.has_value();
        std::string colour = constant_name<aerie_msgs::object_color_t>(o.color);
        for (char& ch : colour)
          ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        const Eigen::Vector2d rel = o.position.head<2>() - scenario_.objects.dropbox;
        log({t_, K::LANDED_OBJECT, o.last_carrier, o.id, rel.norm(),
             place.value_or("outside") + " " + colour});
      }
    } else if (o.moving && !o.delivered) {
      o.velocity = Eigen::Vector3d(std::cos(o.heading), std::sin(o.heading), 0) * o.speed;
      o.position += o.velocity * dt;
      // Turn at the arena edges: reflect the heading.
      if (std::abs(o.position.x()) > hx) {
        o.position.x() = std::copysign(2 * hx, o.position.x()) - o.position.x();
        o.heading = kPi - o.heading;
      }
      if (std::abs(o.position.y()) > hy) {
        o.position.y() = std::copysign(2 * hy, o.position.y()) - o.position.y();
        o.heading = -o.heading;
      }
      o.heading = wrap_pi(o.heading);
    }
  }
  if (platform_) {
    const auto& sched = scenario_.platform.schedule;
    platform_->s = platform_->start_s + schedule_distance(sched, t_);
    Eigen::Vector2d tangent;
    const Eigen::Vector2d p = figure_eight_.point(platform_->s, &tangent);
    platform_->position << p, scenario_.platform.deck_height_m;
    platform_->velocity << tangent * schedule_speed(sched, t_), 0;
    platform_->heading = std::atan2(tangent.y(), tangent.x());
  }
}

std::optional<std::string> World::landing_place(const ObjectState& o) const {
  const Objects& cfg = scenario_.objects;
  if (!cfg.enabled) return std::nullopt;
  const Eigen::Vector2d rel = o.position.head<2>() - cfg.dropbox;
  const double box = cfg.dropbox_size_m / 2, zone = cfg.dropping_zone_size_m / 2;
  if (std::abs(rel.x()) <= box && std::abs(rel.y()) <= box) return "in_box";
  if (std::abs(rel.x()) <= zone && std::abs(rel.y()) <= zone) return "dropping_zone";
  return std::nullopt;
}

void World::step_gripper(MavState& m, double /*dt*/) {
  using B = aerie_msgs::body_state_t;
  const GripperParams& g = scenario_.gripper;
  const std::size_t mi = static_cast<std::size_t>(&m - mavs_.data());
  const Eigen::Quaterniond q = m.orientation();
  const Eigen::Vector3d face = magnet_face(m);
  // Where the plate of `o` is relative to the magnet's axis, horizontally [m].
  const auto plate_offset = [&](const ObjectState& o) {
    return (o.position.head<2>() + o.plate_offset - face.head<2>()).norm();
  };
  const auto hall_sees = [&](const ObjectState& o, double face_gap) {
    const double offset = o.kind == B::KIND_SMALL_OBJECT ? plate_offset(o) : 0.0;
    return face_gap + o.paint_m <= g.hall_range_m && offset <= g.hall_max_offset_m;
  };

  if (m.carrying >= 0) {
    ObjectState& o = objects_[static_cast<std::size_t>(m.carrying)];
    const double load = o.mass_kg * (m.accel + Eigen::Vector3d(0, 0, kG)).norm();
    if (load > o.hold_force_n) {
      log({t_, K::LOST, m.id, o.id, m.position.z(),
           fmt::format("overload {:.2f} N > {:.2f} N", load, o.hold_force_n)});
      o.carried_by = 0;
      o.falling = true;
      o.hold_force_n = 0;
      m.carrying = -1;
      hall_[mi] = false;
    } else {
      const double offset = o.kind == B::KIND_SMALL_OBJECT
                                ? (o.plate_offset + (q * o.held_offset_body).head<2>()).norm()
                                : 0.0;
      hall_[mi] = o.paint_m <= g.hall_range_m && offset <= g.hall_max_offset_m;
    }
    contact_[mi] = Contact{};
    return;
  }

  // The object under the face, if the face is at or below its top (touching: the shaft takes
  // up the rest), or the nearest within the Hall sensors' range above it.
  int touched = -1;
  bool hall = false;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const ObjectState& o = objects_[i];
    if (o.kind == B::KIND_DROPBOX || o.carried_by != 0 || o.falling || o.delivered) continue;
    const Eigen::Vector2d rel = face.head<2>() - o.position.head<2>();
    bool over = false;
    if (o.kind == B::KIND_LARGE_OBJECT) {
      const double c = std::cos(o.heading), sn = std::sin(o.heading);
      over = std::abs(c * rel.x() + sn * rel.y()) <= 1.0 &&
             std::abs(-sn * rel.x() + c * rel.y()) <= 0.075;  // 2 m x 0.15 m
    } else {
      over = rel.norm() <= scenario_.objects.small_diameter_m / 2;
    }
    if (!over) continue;
    const double above = face.z() - o.position.z();  // < 0: pressed, the shaft retracts
    if (above > g.hall_range_m || above < -(g.shaft_stroke_m + 0.1)) continue;
    hall = hall || hall_sees(o, std::max(above, 0.0));
    if (above <= 0 && touched < 0) touched = static_cast<int>(i);
  }
  hall_[mi] = hall;

  Contact& c = contact_[mi];
  if (touched < 0) {
    c = Contact{};
    return;
  }
  if (c.object != touched) {
    // The touch: the MAV meets the shaft's spring at the relative downward speed, and presses
    // with the weight its thrust does not carry.
    const ObjectState& o = objects_[static_cast<std::size_t>(touched)];
    const double mass = total_mass(m);
    const double v_down = std::max(0.0, o.velocity.z() - m.velocity.z());
    const double thrust_z = m.thrust_force_n * (q * Eigen::Vector3d::UnitZ()).z();
    c = Contact{
        touched,
        v_down * std::sqrt(g.shaft_stiffness_npm * mass) + std::max(0.0, mass * kG - thrust_z),
        false};
  }
  if (!c.decided && m.magnet_on) decide_latch(m, c);
}

void World::decide_latch(MavState& m, Contact& c) {
  using B = aerie_msgs::body_state_t;
  const GripperParams& g = scenario_.gripper;
  c.decided = true;
  ObjectState& o = objects_[static_cast<std::size_t>(c.object)];
  const Eigen::Quaterniond q = m.orientation();
  const double tilt = std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
  const Eigen::Vector3d face = magnet_face(m);
  const Eigen::Vector2d from_centre = face.head<2>() - o.position.head<2>();
  const bool small = o.kind == B::KIND_SMALL_OBJECT;
  const double offset = small ? (from_centre - o.plate_offset).norm() : 0.0;
  const double slip = (m.velocity - o.velocity).head<2>().norm();
  const double weight = o.mass_kg * kG;
  const double overlap =
      small ? circle_overlap_fraction(g.magnet_diameter_m / 2,
                                      scenario_.objects.plate_diameter_m / 2, offset)
            : 1.0;
  const double hold =
      g.holding_force_n * std::exp(-o.paint_m / g.gap_decay_m) * overlap * std::cos(tilt);
  std::string failed;
  if (c.force_n > g.max_contact_force_n)
    failed = fmt::format("too_hard {:.2f} N > {:.2f} N", c.force_n, g.max_contact_force_n);
  else if (offset > g.max_offset_m)
    failed = fmt::format("offset {:.3f} m > {:.3f} m", offset, g.max_offset_m);
  else if (slip > g.max_slip_speed_mps)
    failed = fmt::format("slip {:.3f} m/s > {:.3f} m/s", slip, g.max_slip_speed_mps);
  else if (tilt > g.max_tilt_deg * kPi / 180)
    failed = fmt::format("tilt {:.1f} deg > {:.1f} deg", tilt * 180 / kPi, g.max_tilt_deg);
  else if (hold < weight)
    failed = fmt::format("too_heavy {:.2f} N < {:.2f} N", hold, weight);
  const double misalignment = from_centre.norm();
  if (!failed.empty()) {
    log({t_, K::PICKUP_FAILED, m.id, o.id, misalignment, failed});
    return;
  }
  m.carrying = c.object;
  o.carried_by = m.id;
  o.last_carrier = m.id;
  o.moving = false;
  o.delivered = false;
  o.velocity = m.velocity;
  o.hold_force_n = hold;
  o.held_offset_body = q.conjugate() * Eigen::Vector3d(-from_centre.x(), -from_centre.y(), 0);
  log({t_, K::PICKUP, m.id, o.id, misalignment, fmt::format("hold {:.2f} N", hold)});
}

void World::check_collisions() {
  const double r = scenario_.mav.collision_radius_m;
  for (std::size_t i = 0; i < mavs_.size(); ++i)
    for (std::size_t j = i + 1; j < mavs_.size(); ++j) {
      const double d = (mavs_[i].position - mavs_[j].position).norm();
      const bool close = d < r;
      if (close && !in_contact_[i][j]) log({t_, K::COLLISION, mavs_[i].id, mavs_[j].id, d, ""});
      in_contact_[i][j] = close;
    }
}

}  // namespace aerie::sim
