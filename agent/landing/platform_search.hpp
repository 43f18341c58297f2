// The active search for the platform (an addition to the paper, whose MAV hovers over the track
// centre until the platform passes under it): where to hover next so that the deck enters the
// camera's footprint soonest, from what the tracker still believes.
//
// Candidates: points along the track's centre line every candidate_step_m and the MAV's own
// position. (Not the crossing itself: a first detection right on it is ambiguous to the
// filter's reseed, which puts the particles on one straight only; the candidates a metre or two
// from it see both straights as well.) A candidate's arrival time T is the minimum-jerk
// rest-to-rest time the planner needs for the distance from the MAV's stopping point (max(sqrt(5.77
// d / a), 1.875 d / v): the quintic's peak acceleration and speed at reach_accel_mps2 and
// reach_speed_mps). Its mass: the weight of `samples` particles (drawn by weight, systematic) that
// the hover footprint (NadirFootprint) holds at some time in [T, T + window_s], the particles moved
// noise-free at their speeds. Score: mass / (T + window_s), the expected share of the platform
// found per second spent. The particle filter's negative information removes the mass a hover has
// looked at, so the search moves on by itself.
//
// The chosen point is kept until another scores switch_ratio times as much (no dithering between
// near-equal candidates). Deterministic: a function of the filter's particles and the inputs.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "agent/landing/detection_footprint.hpp"
#include "agent/landing/platform_filter.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {

struct SearchConfig {
  double candidate_step_m = 4;    // [m] hover candidates along the track
  int samples = 250;              // particles drawn by weight
  double window_s = 4;            // [s] mass entering the footprint this long after arrival
  double window_step_s = 0.2;     // [s] time step of that test
  double reach_accel_mps2 = 2.5;  // [m/s^2] arrival time estimate: peak acceleration ...
  double reach_speed_mps = 7;     // [m/s] ... and peak speed
  double switch_ratio = 1.25;     // [-] a new point must score this much more than the current
};

struct SearchPoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // [m] [enu] hover over this point
  double arrival_s = 0;                          // [s] estimated
  double mass = 0;                               // [-] weight the footprint holds there
  double score = 0;                              // [1/s] mass / (arrival + window)
};

class PlatformSearch {
 public:
  // @pre `track` outlives the search. @throws std::invalid_argument for a non-positive step,
  // window, acceleration, speed or sample count, or a switch ratio below 1.
  PlatformSearch(const Track& track, SearchConfig config);

  // The point to hover over now (and remembers it). `mav_xy` [m], `mav_velocity` [m/s] [enu].
  const SearchPoint& choose(const PlatformFilter& filter, const Eigen::Vector2d& mav_xy,
                            const Eigen::Vector2d& mav_velocity, const NadirFootprint& footprint);
  // Forgets the current point.
  void reset() { current_.reset(); }
  const std::optional<SearchPoint>& current() const { return current_; }
  const SearchConfig& config() const { return config_; }

 private:
  // Arrival time [s] from the stopping point `from` at `xy`.
  double arrival(const Eigen::Vector2d& from, const Eigen::Vector2d& xy) const;
  SearchPoint score(const Eigen::Vector2d& from, const Eigen::Vector2d& xy,
                    const NadirFootprint& footprint) const;

  const Track& track_;
  SearchConfig config_;
  std::vector<Eigen::Vector2d> candidates_;  // on the track
  // Drawn particles' positions every window_step_s from now: [step * samples + j].
  std::vector<Eigen::Vector2d> future_;
  std::vector<double> weight_;
  int steps_ = 0;
  std::optional<SearchPoint> current_;
};

}  // namespace aerie::landing
