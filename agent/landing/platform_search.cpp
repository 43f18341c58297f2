#include "agent/landing/platform_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerie::landing {

PlatformSearch::PlatformSearch(const Track& track, SearchConfig config)
    : track_(track), config_(config) {
  const SearchConfig& c = config_;
  if (!(c.candidate_step_m > 0) || !(c.window_s > 0) || !(c.window_step_s > 0) ||
      !(c.reach_accel_mps2 > 0) || !(c.reach_speed_mps > 0) || c.samples < 1)
    throw std::invalid_argument(
        "platform search: step, window, acceleration, speed and samples must be positive");
  if (!(c.switch_ratio >= 1))
    throw std::invalid_argument("platform search: switch_ratio must be at least 1");
  const int n = std::max(1, static_cast<int>(std::floor(track.length() / c.candidate_step_m)));
  for (int i = 0; i < n; ++i) candidates_.push_back(track.point(i * track.length() / n));
}

double PlatformSearch::arrival(const Eigen::Vector2d& from, const Eigen::Vector2d& xy) const {
  const double d = (xy - from).norm();
  return std::max(std::sqrt(5.77 * d / config_.reach_accel_mps2),
                  1.875 * d / config_.reach_speed_mps);
}

SearchPoint PlatformSearch::score(const Eigen::Vector2d& from, const Eigen::Vector2d& xy,
                                  const NadirFootprint& footprint) const {
  SearchPoint p;
  p.xy = xy;
  p.arrival_s = arrival(from, xy);
  const int first = static_cast<int>(std::ceil(p.arrival_s / config_.window_step_s - 1e-9));
  const int last = std::min(
      steps_ - 1,
      static_cast<int>(std::floor((p.arrival_s + config_.window_s) / config_.window_step_s)));
  const auto n = weight_.size();
  const double reach2 = footprint.reach_m() * footprint.reach_m();
  for (std::size_t j = 0; j < n; ++j) {
    for (int k = std::max(first, 0); k <= last; ++k) {
      const Eigen::Vector2d off = future_[static_cast<std::size_t>(k) * n + j] - xy;
      if (off.squaredNorm() <= reach2 && footprint.contains(off)) {
        p.mass += weight_[j];
        break;
      }
    }
  }
  p.score = p.mass / (p.arrival_s + config_.window_s);
  return p;
}

const SearchPoint& PlatformSearch::choose(const PlatformFilter& filter,
                                          const Eigen::Vector2d& mav_xy,
                                          const Eigen::Vector2d& mav_velocity,
                                          const NadirFootprint& footprint) {
  const SearchConfig& c = config_;
  // The particles drawn by weight (systematic, fixed offset) and moved noise-free.
  const std::vector<Particle>& ps = filter.particles();
  const auto n = static_cast<std::size_t>(c.samples);
  std::vector<const Particle*> pick;
  pick.reserve(n);
  {
    const double stride = 1.0 / static_cast<double>(n);
    double u = stride / 2, acc = ps[0].weight;
    std::size_t i = 0;
    for (std::size_t j = 0; j < n; ++j, u += stride) {
      while (u > acc && i + 1 < ps.size()) acc += ps[++i].weight;
      pick.push_back(&ps[i]);
    }
  }
  weight_.assign(n, 1.0 / static_cast<double>(n));
  // Far enough ahead for the farthest candidate's window.
  const double speed = mav_velocity.norm();
  const Eigen::Vector2d from = mav_xy + mav_velocity * (speed / (2 * c.reach_accel_mps2));
  double horizon = 0;
  for (const Eigen::Vector2d& q : candidates_) horizon = std::max(horizon, arrival(from, q));
  horizon += c.window_s;
  steps_ = static_cast<int>(std::floor(horizon / c.window_step_s)) + 1;
  future_.resize(static_cast<std::size_t>(steps_) * n);
  for (int k = 0; k < steps_; ++k) {
    const double t = k * c.window_step_s;
    for (std::size_t j = 0; j < n; ++j)
      future_[static_cast<std::size_t>(k) * n + j] =
          track_.position(pick[j]->s + pick[j]->dir * pick[j]->v * t, pick[j]->d);
  }

  SearchPoint best = score(from, mav_xy, footprint);
  for (const Eigen::Vector2d& q : candidates_) {
    const SearchPoint s = score(from, q, footprint);
    if (s.score > best.score) best = s;
  }
  if (current_) {
    const SearchPoint kept = score(from, current_->xy, footprint);
    if (!(best.score > c.switch_ratio * kept.score)) best = kept;
  }
  current_ = best;
  return *current_;
}

}  // namespace aerie::landing
