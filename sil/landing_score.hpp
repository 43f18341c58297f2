// Scoring Challenge 1 (land on the moving platform) from what crosses the bus: the simulator's
// world events (sim_event_t: ARMED, LANDED / CRASH on the "platform", DISARMED) and its ground
// truth (sim_ground_truth_t: the MAVs and the platform). Nothing of the agent's word: a landing
// is the world's touchdown on the deck and the motors off there.
//
//   landed                   a MAV touched down on the deck without crashing and its motors
//                            went off while it stood there (or just before: a land detector
//                            cuts them a few centimetres up, and the MAV drops onto the deck)
//   landing_time_s           [s] its ARMED event (the START command arms it) to its DISARMED
//   platform_speed_kmh       [km/h] the platform's speed at the touchdown
//   touchdown_offset_m       [m] horizontal distance of the MAV from the deck's centre there
//   touchdown_rel_speed_mps  [m/s] speed relative to the deck at contact (the world's impact)
//   unsafe_descents          times a MAV started sinking (faster than unsafe_sink_mps) below
//                            unsafe_height_m over the ground while not over the deck
//   crashes                  the world's CRASH events (any surface)
// The last touchdown on the deck (a MAV may touch and lift off again before it stays) is scored.
// One scorer per run; single-threaded.
#pragma once

#include <map>
#include <optional>

#include <Eigen/Core>

#include "aerie_msgs/sim_event_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"

namespace aerie::sil {

struct LandingScoreOptions {
  double unsafe_height_m = 3.0;    // [m] enu z
  double unsafe_sink_mps = 0.3;    // [m/s] what counts as descending
  double deck_size_m = 1.5;        // [m] side of the square deck
  double standing_height_m = 0.5;  // [m] over the ground or deck: standing, not flying
};

struct LandingScore {
  bool landed = false;
  std::optional<double> landing_time_s;
  std::optional<double> platform_speed_kmh;
  std::optional<double> touchdown_offset_m;
  std::optional<double> touchdown_rel_speed_mps;
  int unsafe_descents = 0;
  int crashes = 0;
};

class LandingScorer {
 public:
  explicit LandingScorer(LandingScoreOptions options = {});
  void truth(const aerie_msgs::sim_ground_truth_t& msg);
  void event(const aerie_msgs::sim_event_t& msg);
  const LandingScore& score() const { return score_; }

 private:
  struct Mav {
    std::optional<double> armed_s;     // [s] world time of the last ARMED
    std::optional<double> disarmed_s;  // [s] of the last DISARMED since, while not landed
    bool unsafe = false;               // inside an unsafe descent now
    bool on_deck = false;              // touched down on the deck (not crashed), motors still on
  };
  struct Deck {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    double heading = 0;
  };
  bool over_deck(const Eigen::Vector2d& p) const;

  LandingScoreOptions options_;
  LandingScore score_;
  std::map<int, Mav> mavs_;
  std::optional<Deck> deck_;
  std::map<int, Eigen::Vector3d> mav_positions_;  // newest truth
  std::optional<int> pending_offset_;  // the scored touchdown's MAV, offset at the next truth
  std::optional<int> scored_;          // the MAV whose touchdown is scored
};

}  // namespace aerie::sil
