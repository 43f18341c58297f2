#include "agent/pickup/target_choice.hpp"

#include <cmath>
#include <limits>

namespace aerie::pickup {

bool contains(const aerie_msgs::polygon_t& polygon, const Eigen::Vector2d& p) {
  const std::size_t n = std::min(polygon.east.size(), polygon.north.size());
  if (n < 3) return false;
  bool in = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = polygon.east[i], yi = polygon.north[i];
    const double xj = polygon.east[j], yj = polygon.north[j];
    if ((yi > p.y()) != (yj > p.y()) && p.x() < (xj - xi) * (p.y() - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

bool contains(const aerie_msgs::region_t& region, const Eigen::Vector2d& p) {
  if (!contains(region.outer, p)) return false;
  for (const aerie_msgs::polygon_t& h : region.holes)
    if (contains(h, p)) return false;
  return true;
}

TargetVerdict judge(const tracking::Track& track, const TargetArea& area,
                    const std::map<int, int>& attempts, const std::vector<Eigen::Vector2d>& taken,
                    const TargetRules& rules) {
  if (!track.confirmed()) return TargetVerdict::kUnconfirmed;
  if (track.large) return TargetVerdict::kLarge;
  const Eigen::Vector2d p = track.position().head<2>();
  bool inside = false;
  for (const aerie_msgs::region_t& r : area.regions) inside = inside || contains(r, p);
  if (!inside) return TargetVerdict::kOutsideRegion;
  if (contains(area.dropping_zone, p)) return TargetVerdict::kInDroppingZone;
  if ((p - area.dropbox).norm() < rules.dropbox_clearance_m) return TargetVerdict::kNearDropbox;
  if (const auto it = attempts.find(track.id);
      it != attempts.end() && it->second >= rules.max_attempts)
    return TargetVerdict::kTooManyAttempts;
  for (const Eigen::Vector2d& q : taken)
    if ((p - q).norm() < rules.skip_radius_m) return TargetVerdict::kTakenByOther;
  return TargetVerdict::kValid;
}

std::optional<int> choose_target(const std::vector<tracking::Track>& tracks,
                                 const Eigen::Vector3d& mav, double now_s, const TargetArea& area,
                                 const std::map<int, int>& attempts,
                                 const std::vector<Eigen::Vector2d>& taken,
                                 const TargetRules& rules) {
  std::optional<int> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const tracking::Track& t : tracks) {
    if (judge(t, area, attempts, taken, rules) != TargetVerdict::kValid) continue;
    if (t.moving && t.hits < rules.moving_min_hits) continue;
    if (now_s - t.seen_s >= to_seconds(rules.reacquire_after)) continue;
    const double d = (t.position().head<2>() - mav.head<2>()).norm();
    if (d > rules.max_distance_m) continue;
    if (d < best_d) {
      best_d = d;
      best = t.id;
    }
  }
  return best;
}

std::optional<int> reacquire(const std::vector<tracking::Track>& tracks,
                             const tracking::Track& target, double now_s,
                             const TargetRules& rules) {
  bool live = false;
  for (const tracking::Track& t : tracks)
    if (t.id == target.id && now_s - t.seen_s < to_seconds(rules.reacquire_after)) live = true;
  if (live) return std::nullopt;
  std::optional<int> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const tracking::Track& t : tracks) {
    if (t.id == target.id || t.colour != target.colour || t.large != target.large ||
        t.seen_s <= target.seen_s)
      continue;
    // Near where the target was predicted to be, or where it was last seen: a disc that turned
    // (at the arena's edge) leaves its prediction, at most at its own speed.
    const double dt = t.seen_s - target.stamp_s;
    const Eigen::Vector2d predicted = target.position().head<2>() + target.velocity() * dt;
    const double d = std::min((t.position().head<2>() - predicted).norm(),
                              (t.position().head<2>() - target.position().head<2>()).norm());
    if (d <= rules.reacquire_radius_m + target.velocity().norm() * dt && d < best_d) {
      best_d = d;
      best = t.id;
    }
  }
  return best;
}

}  // namespace aerie::pickup
