#include "coverage/lawnmower.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace aerie::coverage {

double max_sweep_spacing(double altitude_m, double fov_rad, double overlap) {
  return (1 - overlap) * 2 * altitude_m * std::tan(fov_rad / 2);
}

namespace {

// Moves from `inner` (free) towards `outer` as far as free space allows.
Point cut_back(const Point& inner, const Point& outer, const FreeSpace* space) {
  if (space == nullptr || (outer - inner).squaredNorm() < 1e-18) return outer;
  return inner + (outer - inner) * space->free_fraction(inner, outer);
}

}  // namespace

Sweeps sweeps_along(const Ring& convex, const Point& along, double d_max, const FreeSpace* space,
                    double reach) {
  Sweeps s;
  s.along = along.normalized();
  const Point left(-s.along.y(), s.along.x());
  const auto [vlo, vhi] = extent_along(convex, left);
  const double width = vhi - vlo;
  s.count = std::max(1, static_cast<int>(std::ceil(width / d_max - 1e-9)));
  s.spacing = width / s.count;
  for (int i = 0; i < s.count; ++i) {
    const double v = vlo + (i + 0.5) * s.spacing;
    // The strip this sweep covers: [v - spacing/2, v + spacing/2] across the sweep direction.
    Ring strip = clip_left(convex, left * (v - s.spacing / 2), s.along);
    if (!strip.empty()) strip = clip_left(strip, left * (v + s.spacing / 2), -s.along);
    // The chord of the sweep line itself (a thin strip stands in for the line).
    Ring chord = clip_left(convex, left * (v - 1e-7), s.along);
    if (!chord.empty()) chord = clip_left(chord, left * (v + 1e-7), -s.along);
    if (strip.empty() || chord.empty()) continue;
    const auto [alo, ahi] = extent_along(strip, s.along);
    const auto [clo, chi] = extent_along(chord, s.along);
    const Point c0 = s.along * clo + left * v, c1 = s.along * chi + left * v;
    const Point e0 = s.along * std::min(alo + reach, clo) + left * v;
    const Point e1 = s.along * std::max(ahi - reach, chi) + left * v;
    s.lines.emplace_back(cut_back(c0, e0, space), cut_back(c1, e1, space));
  }
  s.count = static_cast<int>(s.lines.size());
  return s;
}

std::vector<Point> lawnmower_path(const Sweeps& sweeps, int variant) {
  std::vector<Point> path;
  const int n = static_cast<int>(sweeps.lines.size());
  const bool from_last = (variant & 1) != 0;
  bool forward = (variant & 2) == 0;
  for (int k = 0; k < n; ++k) {
    const auto& [a, b] = sweeps.lines[static_cast<std::size_t>(from_last ? n - 1 - k : k)];
    if (forward) {
      path.push_back(a);
      path.push_back(b);
    } else {
      path.push_back(b);
      path.push_back(a);
    }
    forward = !forward;
  }
  return path;
}

Sweeps best_sweeps(const Ring& convex, double d_max, const FreeSpace* space, const Kinematics& k,
                   double reach) {
  Sweeps best;
  double best_time = std::numeric_limits<double>::infinity();
  std::vector<Point> tried;
  for (std::size_t i = 0, n = convex.size(); i < n; ++i) {
    const Point e = convex[(i + 1) % n] - convex[i];
    if (e.norm() < 1e-9) continue;
    const Point dir = e.normalized();
    bool seen = false;
    for (const Point& t : tried) seen |= std::abs(t.x() * dir.y() - t.y() * dir.x()) < 1e-9;
    if (seen) continue;
    tried.push_back(dir);
    Sweeps s = sweeps_along(convex, dir, d_max, space, reach);
    const double t = path_time(lawnmower_path(s, 0), k);
    if (t < best_time - 1e-9) {
      best_time = t;
      best = std::move(s);
    }
  }
  return best;
}

const Sweeps& SweepCache::best(const Ring& convex, double d_max, double reach) {
  std::vector<std::uint64_t> key;
  key.reserve(2 * convex.size() + 2);
  for (const Point& p : convex) {
    key.push_back(std::bit_cast<std::uint64_t>(p.x()));
    key.push_back(std::bit_cast<std::uint64_t>(p.y()));
  }
  key.push_back(std::bit_cast<std::uint64_t>(d_max));
  key.push_back(std::bit_cast<std::uint64_t>(reach));
  auto it = memo_.find(key);
  if (it == memo_.end())
    it = memo_.emplace(std::move(key), best_sweeps(convex, d_max, space_, k_, reach)).first;
  return it->second;
}

}  // namespace aerie::coverage
