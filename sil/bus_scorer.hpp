// A MissionScorer (sil/mission_score.hpp) listening on a bus: it subscribes to the simulator's
// ground truth (channels::kSimGroundTruth) and world events (kSimEvent), the agents' status
// (kAgentStatus), odometry (kOdometry) and object reports (kObjectReport) and publishes nothing, so
// it scores a lockstep mission on an InProcessBus and a multi-process one on an LcmBus alike.
// Handlers run on the thread that dispatches the bus.
#pragma once

#include <optional>

#include "coverage/arena.hpp"
#include "coverage/planner.hpp"
#include "protocol/bus.hpp"
#include "sil/landing_score.hpp"
#include "sil/mission_score.hpp"

namespace aerie::sil {

class BusScorer {
 public:
  // Scores the free area of `arena` (coverage::compute_free_area) with the camera footprint of
  // `params` (fov_deg, aspect), deliveries with `points` and violations of `dropbox` (unset:
  // none); subscribes at once, in the order truth, status, odometry, events, object reports.
  // @pre bus outlives the scorer. @throws as coverage::compute_free_area.
  BusScorer(Bus& bus, const coverage::Arena& arena, const coverage::PlanParams& params,
            const PointsTable& points, std::optional<BoxAirspace> dropbox);
  BusScorer(const BusScorer&) = delete;
  BusScorer& operator=(const BusScorer&) = delete;

  // The figures so far (see MissionScorer::score).
  MissionScore score() const { return scorer_.score(); }
  // Challenge 1's figures so far (see LandingScorer), from the same truth and events.
  const LandingScore& landing() const { return landing_.score(); }

 private:
  MissionScorer scorer_;
  LandingScorer landing_;
  Subscription truth_, status_, odometry_, events_, reports_;
};

}  // namespace aerie::sil
