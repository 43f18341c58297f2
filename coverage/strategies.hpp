// The share stage of the planner: ways to cut the convex pieces of the area into one share per
// agent holding given fractions of it, each with the way its shares are flown.
//   - "visiting order": along a visiting order of the pieces, cutting the piece where a share ends
//     along its sweep direction; each share flown as lawnmowers over its regions.
//   - "bands": parallel bands along (and across) the longest edge of the largest component.
//   - "lanes": whole pairs of lanes of one sweep grid over all pieces (lanes.hpp), flown lane by
//     lane; a lane crossing several pieces is flown once.
// Every share's regions are convex, and the regions of all shares tile the pieces.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "coverage/free_space.hpp"
#include "coverage/lanes.hpp"
#include "coverage/plan.hpp"
#include "coverage/sharing.hpp"

namespace aerie::coverage {

// One agent's part of the area: its convex regions, and for "lanes" the lane sections that see
// them.
struct Share {
  std::vector<Ring> regions;
  std::vector<LaneSection> sections;
};

class SharingStrategy {
 public:
  explicit SharingStrategy(std::string name) : name_(std::move(name)) {}
  virtual ~SharingStrategy() = default;
  SharingStrategy(const SharingStrategy&) = delete;
  SharingStrategy& operator=(const SharingStrategy&) = delete;

  const std::string& name() const { return name_; }

  // One share per fraction (the fractions sum to 1), share g holding about fractions[g] of the
  // area (of its flying length for "lanes"); `starts[g]` [m] [enu] is where share g's agent
  // starts, or the agents' mean start while shares are not yet given to agents.
  virtual std::vector<Share> share(const std::vector<double>& fractions,
                                   const std::vector<Point>& starts) const = 0;

  // The flight plan of `agent` over `share`, one of this strategy's.
  virtual AgentPlan route(const AgentSpec& agent, const Share& share, const FreeSpace& space,
                          const PlanParams& params) const = 0;

  // True when its shares can leave an agent without a sweep or (not seen) lose area: every trial
  // is checked, and balancing gives up once it is clearly worse than the best plan so far.
  virtual bool speculative() const { return false; }

 private:
  std::string name_;
};

// The strategies worth trying for `agents` over `pieces` (the convex decomposition of
// `to_cover`), in the order they are tried: visiting order, bands (two directions, for more than
// one agent), lanes (two directions).
std::vector<std::unique_ptr<SharingStrategy>> sharing_strategies(
    const FreeArea& to_cover, const std::vector<Piece>& pieces,
    const std::vector<AgentSpec>& agents, const FreeSpace& space, const PlanParams& params);

// [m] the smallest sweep spacing of all agents: what pieces are measured and cut at.
double reference_spacing(const std::vector<AgentSpec>& agents, const PlanParams& params);

// [m] [enu] the agents' mean start (their `start`, else their launch point).
Point mean_start(const std::vector<AgentSpec>& agents);

}  // namespace aerie::coverage
