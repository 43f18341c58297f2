#include "agent/delivery/delivery.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace aerie::delivery {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kLegOverheadS = 0.5;  // arrival detection at the end of each leg
constexpr double kSettleS = 1.0;       // hovering still over the drop point before the release

Eigen::Vector2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

double wrap_pi(double a) { return std::remainder(a, 2 * kPi); }

// Distance from c to the segment a-b.
double segment_distance(const Eigen::Vector2d& c, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double l2 = d.squaredNorm();
  const double s = l2 > 0 ? std::clamp((c - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + s * d - c).norm();
}

bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

bool finite(double x) { return std::isfinite(x); }

}  // namespace

void check_config(const DeliveryConfig& c) {
  const auto positive = [](Duration d) { return d > Duration::zero(); };
  if (c.slots < 1 || !finite(c.first_angle_deg) || !(c.wait_radius_m > 0) ||
      !(c.transit_radius_m > c.wait_radius_m) || !finite(c.transit_radius_m) ||
      !(c.ring_step_deg >= 1 && c.ring_step_deg <= 90) || !(c.drop_height_m > 0) ||
      !finite(c.drop_height_m) || !(c.drop_tolerance_m > 0) || !(c.drop_speed_mps > 0) ||
      c.release_time < Duration::zero() || !positive(c.settle_timeout) ||
      !positive(c.grant_timeout) || c.lease_reserve < Duration::zero() ||
      c.rerequest_after < Duration::zero() || !(c.zone_drop_radius_m >= 0) ||
      !finite(c.zone_drop_radius_m) || !positive(c.zone_slot) || c.zone_guard < Duration::zero() ||
      !(c.held_off_radius_m > 0) || !finite(c.held_off_radius_m) || !(c.held_off_speed_mps > 0) ||
      !positive(c.held_off) || !(c.speed_mps > 0) || !finite(c.speed_mps) ||
      !(c.acceleration_mps2 > 0) || !finite(c.acceleration_mps2))
    throw std::invalid_argument(
        "delivery: slots >= 1, 0 < wait radius < transit radius, ring step 1..90 deg, positive "
        "drop height, tolerance, speeds, held-off radius and time, settle time-out, grant "
        "time-out and zone slot, "
        "non-negative release time, reserve, re-request delay, zone radius and guard");
}

DropSite drop_site(const aerie_msgs::arena_t& arena) {
  DropSite s;
  s.box = {arena.dropbox.x, arena.dropbox.y, arena.dropbox.z};
  if (!s.box.allFinite()) throw std::invalid_argument("drop site: the drop box is not finite");
  const aerie_msgs::polygon_t& z = arena.dropping_zone;
  const std::size_t n = static_cast<std::size_t>(std::max(z.num_points, 0));
  if (n > 0 && n < 3)
    throw std::invalid_argument("drop site: a dropping zone of " + std::to_string(n) +
                                " points (at least 3)");
  for (std::size_t i = 0; i < n && i < z.east.size() && i < z.north.size(); ++i) {
    const Eigen::Vector2d p(z.east[i], z.north[i]);
    if (!p.allFinite()) throw std::invalid_argument("drop site: a dropping zone point not finite");
    s.zone.push_back(p);
  }
  s.zone_centre = s.box.head<2>();
  if (!s.zone.empty()) {
    // Area centroid (shoelace); the vertex mean for a degenerate ring.
    double area = 0;
    Eigen::Vector2d c = Eigen::Vector2d::Zero(), mean = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < s.zone.size(); ++i) {
      const Eigen::Vector2d& a = s.zone[i];
      const Eigen::Vector2d& b = s.zone[(i + 1) % s.zone.size()];
      const double cross = a.x() * b.y() - b.x() * a.y();
      area += cross;
      c += (a + b) * cross;
      mean += a;
    }
    s.zone_centre = std::abs(area) > 1e-9 ? Eigen::Vector2d(c / (3 * area))
                                          : Eigen::Vector2d(mean / double(s.zone.size()));
  }
  return s;
}

int slot_of(std::int32_t agent_id, const DeliveryConfig& c) {
  const int k = (agent_id - 1) % c.slots;
  return k < 0 ? k + c.slots : k;
}

namespace {
double slot_angle(int slot, const DeliveryConfig& c) {
  return c.first_angle_deg * kPi / 180 + 2 * kPi * slot / c.slots;
}
}  // namespace

Eigen::Vector2d waiting_point(const DropSite& s, int slot, const DeliveryConfig& c) {
  return s.box.head<2>() + c.wait_radius_m * unit(slot_angle(slot, c));
}

Eigen::Vector2d zone_drop_point(const DropSite& s, int slot, const DeliveryConfig& c) {
  const Eigen::Vector2d u = unit(slot_angle(slot, c));
  double r = c.zone_drop_radius_m;
  if (s.zone.empty()) return s.zone_centre + r * u;
  // Pulled in by 5 % steps until inside (the centroid of a convex zone is inside).
  for (int i = 0; i < 20 && !inside(s.zone, s.zone_centre + r * u); ++i)
    r -= c.zone_drop_radius_m * 0.05;
  return s.zone_centre + std::max(r, 0.0) * u;
}

std::vector<Eigen::Vector2d> route_around_box(const DropSite& s, const Eigen::Vector2d& from,
                                              const Eigen::Vector2d& to, const DeliveryConfig& c) {
  const Eigen::Vector2d centre = s.box.head<2>();
  const double ring = c.transit_radius_m;
  const double eps = 1e-6;
  if ((from - centre).norm() >= ring - eps && (to - centre).norm() >= ring - eps &&
      segment_distance(centre, from, to) >= ring - eps)
    return {to};
  std::vector<Eigen::Vector2d> r;
  const auto push = [&r, &from](const Eigen::Vector2d& p) {
    const Eigen::Vector2d& last = r.empty() ? from : r.back();
    if ((p - last).norm() > 0.05) r.push_back(p);
  };
  const Eigen::Vector2d df = from - centre, dt = to - centre;
  const double af = std::atan2(df.y(), df.x());
  const double sweep = wrap_pi(std::atan2(dt.y(), dt.x()) - af);
  const int steps =
      std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / (c.ring_step_deg * kPi / 180))));
  for (int i = 0; i <= steps; ++i) push(centre + ring * unit(af + sweep * i / steps));
  push(to);
  if (r.empty() || (r.back() - to).norm() > 0.05) r.push_back(to);
  return r;
}

std::optional<Time> zone_slot_end(Time now, int slot, const DeliveryConfig& c) {
  const Duration cycle = c.zone_slot * c.slots;
  Duration pos = now.time_since_epoch() % cycle;
  if (pos < Duration::zero()) pos += cycle;
  const Duration start = c.zone_slot * slot;
  if (pos < start + c.zone_guard || pos >= start + c.zone_slot) return std::nullopt;
  return now - pos + start + c.zone_slot;
}

bool dropping(Phase p) {
  return p == Phase::kApproach || p == Phase::kSettle || p == Phase::kRelease ||
         p == Phase::kClimb || p == Phase::kBack;
}

double leg_time_s(double length, const DeliveryConfig& c) {
  const double v = c.speed_mps, a = c.acceleration_mps2;
  if (!(length > 0)) return 0;
  return length < v * v / a ? 2 * std::sqrt(length / a) : v / a + length / v;
}

Delivery::Delivery(DeliveryConfig config, std::int32_t agent_id, LeaseClient& lease,
                   navigation::Navigator& navigator)
    : config_((check_config(config), config)),
      agent_id_(agent_id),
      slot_(slot_of(agent_id, config_)),
      lease_(lease),
      nav_(navigator) {}

void Delivery::start(Time now, const Eigen::Vector3d& position, const DropSite& site,
                     double altitude, const Eigen::Vector3d& resume_to) {
  if (!position.allFinite() || !std::isfinite(altitude) || !resume_to.allFinite())
    throw std::invalid_argument("delivery: start with a non-finite position or altitude");
  if (phase_ != Phase::kIdle && phase_ != Phase::kDone) stop();
  site_ = site;
  altitude_ = altitude;
  resume_to_ = resume_to;
  target_ = Target::kDropBox;
  zone_reason_.clear();
  released_ = false;
  token_ = 0;
  next_request_ = now;
  phase_ = Phase::kToWait;
  phase_since_ = now;
  fly_route(
      now, position,
      route_around_box(site_, position.head<2>(), waiting_point(site_, slot_, config_), config_));
}

void Delivery::stop() {
  if (phase_ == Phase::kIdle) return;
  lease_.release();
  legs_.clear();
  phase_ = Phase::kIdle;
}

void Delivery::go(Time now, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  legs_.clear();
  nav_.go_to(now, from, to);
}

void Delivery::fly_route(Time now, const Eigen::Vector3d& from,
                         const std::vector<Eigen::Vector2d>& r) {
  legs_.clear();
  for (const Eigen::Vector2d& p : r) legs_.emplace_back(p.x(), p.y(), altitude_);
  if (!next_leg(now, from)) nav_.hold(now, from);
}

bool Delivery::next_leg(Time now, const Eigen::Vector3d& from) {
  if (legs_.empty()) return false;
  leg_end_ = legs_.front();
  legs_.erase(legs_.begin());
  held_off_since_.reset();
  nav_.go_to(now, from, leg_end_);
  return true;
}

bool Delivery::leg_done(Time now, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  if (nav_.done()) return true;
  const bool held = !legs_.empty() &&
                    (p.head<2>() - leg_end_.head<2>()).norm() <= config_.held_off_radius_m &&
                    v.norm() < config_.held_off_speed_mps;
  if (!held) {
    held_off_since_.reset();
    return false;
  }
  if (!held_off_since_) held_off_since_ = now;
  if (now - *held_off_since_ < config_.held_off) return false;
  spdlog::info("agent {}: held off the ring waypoint ({:.1f}, {:.1f}) at {:.1f} m: on to the next",
               agent_id_, leg_end_.x(), leg_end_.y(), (p - leg_end_).head<2>().norm());
  return true;
}

Dropped Delivery::finish() {
  phase_ = Phase::kDone;
  Dropped d;
  d.target = target_;
  d.position = drop_point();
  d.fencing_token = target_ == Target::kDropBox ? token_ : 0;
  return d;
}

Eigen::Vector3d Delivery::drop_point() const {
  if (target_ == Target::kDropBox)
    return {site_.box.x(), site_.box.y(), site_.box.z() + config_.drop_height_m};
  const Eigen::Vector2d z = zone_drop_point(site_, slot_, config_);
  return {z.x(), z.y(), site_.ground_z + config_.drop_height_m};
}

double Delivery::drop_leg_s() const {
  const Eigen::Vector2d w2 = waiting_point(site_, slot_, config_);
  const double leg = (drop_point() - Eigen::Vector3d(w2.x(), w2.y(), altitude_)).norm();
  return 2 * (leg_time_s(leg, config_) + kLegOverheadS) + kSettleS +
         to_seconds(config_.release_time);
}

bool Delivery::permitted(Time now, double needed_s) const {
  if (target_ == Target::kDropBox)
    return lease_.holding() && lease_.token() == token_ &&
           to_seconds(lease_.holding_until() - now) >= needed_s;
  const std::optional<Time> end = zone_slot_end(now, slot_, config_);
  return end && to_seconds(*end - now) >= needed_s + to_seconds(config_.zone_guard);
}

void Delivery::to_zone(std::string reason) {
  if (target_ != Target::kDroppingZone)
    spdlog::warn("agent {}: delivering into the dropping zone: {}", agent_id_, reason);
  target_ = Target::kDroppingZone;
  zone_reason_ = std::move(reason);
  token_ = 0;
}

void Delivery::abandon_drop(Time now, const Eigen::Vector3d& p) {
  spdlog::warn("agent {}: {} no longer permitted: climbing out with the disc", agent_id_,
               target_ == Target::kDropBox ? "drop box lease" : "zone slot");
  go(now, p, {p.x(), p.y(), altitude_});
  phase_ = Phase::kClimb;
  phase_since_ = now;
}

std::optional<Dropped> Delivery::update(Time now, const Eigen::Vector3d& p,
                                        const Eigen::Vector3d& v, bool ground_station_gone) {
  const Eigen::Vector2d w2 = waiting_point(site_, slot_, config_);
  const Eigen::Vector3d w(w2.x(), w2.y(), altitude_);
  const double reserve = to_seconds(config_.lease_reserve);
  const auto set = [&](Phase next) {
    phase_ = next;
    phase_since_ = now;
  };
  switch (phase_) {
    case Phase::kToWait:
      if (!leg_done(now, p, v) || next_leg(now, p)) break;
      nav_.hold(now, w);
      waiting_since_ = now;
      set(Phase::kWaiting);
      if (ground_station_gone)
        to_zone("no ground station");
      else
        lease_.request();
      break;
    case Phase::kWaiting:
      if (target_ == Target::kDropBox) {
        if (ground_station_gone) {
          lease_.release();
          to_zone("no ground station");
          break;
        }
        if (lease_.state() == LeaseState::kUnreachable) {
          to_zone("the semaphore server does not answer");
          break;
        }
        if (now - waiting_since_ >= config_.grant_timeout) {
          lease_.release();
          to_zone(fmt::format("no grant within {:.0f} s", to_seconds(config_.grant_timeout)));
          break;
        }
        if (lease_.state() == LeaseState::kIdle) {
          // Not asked yet, the lease ran out, or it was too short: ask (again).
          if (now >= next_request_) lease_.request();
          break;
        }
        if (!lease_.holding()) break;
        // The grant's fencing token is the one the drop goes under; the lease must outlast the
        // whole drop leg.
        token_ = lease_.token();
        if (!permitted(now, drop_leg_s() + reserve)) {
          spdlog::warn("agent {}: lease {} leaves {:.1f} s, the drop takes {:.1f} s: asking again",
                       agent_id_, lease_.token(), to_seconds(lease_.holding_until() - now),
                       drop_leg_s() + reserve);
          lease_.release();
          next_request_ = now + config_.rerequest_after;
          break;
        }
      } else if (!permitted(now, drop_leg_s() + reserve)) {
        break;  // not this MAV's slot, or too little of it left
      }
      // Down from the waiting point to the drop point in one straight leg.
      go(now, p, drop_point());
      set(Phase::kApproach);
      break;
    case Phase::kApproach:
      if (!permitted(now, 0)) {
        abandon_drop(now, p);
        break;
      }
      if (!nav_.done()) break;
      nav_.hold(now, drop_point());
      set(Phase::kSettle);
      break;
    case Phase::kSettle: {
      if (!permitted(now, 0) || now - phase_since_ >= config_.settle_timeout) {
        abandon_drop(now, p);
        break;
      }
      const Eigen::Vector3d d = drop_point();
      if ((p.head<2>() - d.head<2>()).norm() > config_.drop_tolerance_m ||
          v.norm() > config_.drop_speed_mps)
        break;
      if (release) release();
      released_ = true;
      set(Phase::kRelease);
      break;
    }
    case Phase::kRelease:
      if (now - phase_since_ < config_.release_time) break;
      go(now, p, w);
      set(Phase::kBack);
      break;
    case Phase::kClimb:
      if (!nav_.done()) break;
      go(now, p, w);
      set(Phase::kBack);
      break;
    case Phase::kBack: {
      if (!nav_.done()) break;
      if (target_ == Target::kDropBox) lease_.release();  // out of the box's airspace: free it
      if (!released_) {
        // The drop was abandoned with the disc: wait for the next lease or slot.
        nav_.hold(now, w);
        waiting_since_ = now;
        set(Phase::kWaiting);
        if (target_ == Target::kDropBox && !ground_station_gone) lease_.request();
        break;
      }
      // Out along the ring and back to where the exploration was left, which resumes there.
      set(Phase::kLeave);
      fly_route(now, p, route_around_box(site_, w.head<2>(), resume_to_.head<2>(), config_));
      break;
    }
    case Phase::kLeave:
      if (!leg_done(now, p, v) || next_leg(now, p)) break;
      return finish();
    case Phase::kDone:
    case Phase::kIdle:
      break;
  }
  return std::nullopt;
}

}  // namespace aerie::delivery
