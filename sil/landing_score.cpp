#include "sil/landing_score.hpp"

#include <cmath>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"

namespace aerie::sil {

namespace {
using K = aerie_msgs::sim_event_kind_t;
using B = aerie_msgs::body_state_t;

Eigen::Vector3d vec(const aerie_msgs::vec3_t& v) { return {v.x, v.y, v.z}; }

double heading_of(const double q[4]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}
}  // namespace

LandingScorer::LandingScorer(LandingScoreOptions options) : options_(options) {}

bool LandingScorer::over_deck(const Eigen::Vector2d& p) const {
  if (!deck_) return false;
  const Eigen::Vector2d d = p - deck_->position.head<2>();
  const double c = std::cos(deck_->heading), s = std::sin(deck_->heading);
  const double half = options_.deck_size_m / 2;
  return std::abs(c * d.x() + s * d.y()) <= half && std::abs(-s * d.x() + c * d.y()) <= half;
}

void LandingScorer::truth(const aerie_msgs::sim_ground_truth_t& msg) {
  for (const B& b : msg.bodies) {
    if (b.kind != B::KIND_PLATFORM) continue;
    deck_ = Deck{vec(b.position), vec(b.velocity), heading_of(b.orientation)};
  }
  for (const B& b : msg.bodies) {
    if (b.kind != B::KIND_MAV) continue;
    const Eigen::Vector3d p = vec(b.position), v = vec(b.velocity);
    mav_positions_[b.id] = p;
    Mav& m = mavs_[b.id];
    const bool deck = over_deck(p.head<2>());
    const double surface = deck ? deck_->position.z() : 0.0;
    const bool flying = p.z() - surface > options_.standing_height_m;
    const bool unsafe =
        flying && !deck && p.z() < options_.unsafe_height_m && v.z() < -options_.unsafe_sink_mps;
    if (unsafe && !m.unsafe) ++score_.unsafe_descents;
    m.unsafe = unsafe;
  }
  if (pending_offset_ && deck_) {
    if (auto it = mav_positions_.find(*pending_offset_); it != mav_positions_.end())
      score_.touchdown_offset_m = (it->second.head<2>() - deck_->position.head<2>()).norm();
    pending_offset_.reset();
  }
}

void LandingScorer::event(const aerie_msgs::sim_event_t& msg) {
  Mav& m = mavs_[msg.body];
  const bool on_platform = msg.detail == "platform" || msg.detail == "platform_side";
  switch (msg.kind.value) {
    case K::ARMED:
      m.armed_s = msg.t_s;
      m.disarmed_s.reset();
      break;
    case K::CRASH:
      ++score_.crashes;
      m.on_deck = false;
      [[fallthrough]];
    case K::LANDED:
      if (!on_platform || score_.landed) break;  // the touchdown that ends on the deck
      scored_ = msg.body;
      score_.touchdown_rel_speed_mps = msg.value;
      if (deck_) score_.platform_speed_kmh = deck_->velocity.head<2>().norm() * 3.6;
      pending_offset_ = msg.body;
      m.on_deck = msg.kind.value == K::LANDED;
      if (m.on_deck && m.disarmed_s) {  // motors off just above the deck
        score_.landed = true;
        if (m.armed_s) score_.landing_time_s = *m.disarmed_s - *m.armed_s;
      }
      break;
    case K::TAKEOFF:
      m.on_deck = false;
      break;
    case K::DISARMED:
      m.disarmed_s = msg.t_s;
      if (m.on_deck && scored_ == msg.body && !score_.landed) {
        score_.landed = true;
        if (m.armed_s) score_.landing_time_s = msg.t_s - *m.armed_s;
      }
      break;
    default:
      break;
  }
}

}  // namespace aerie::sil
