#include "coverage/strategies.hpp"

#include <limits>
#include <optional>
#include <utility>

#include "coverage/lawnmower.hpp"
#include "coverage/routing.hpp"

namespace aerie::coverage {
namespace {

// Unit direction of the longest outer edge of the largest component of `area` (east if none).
Point longest_edge_direction(const FreeArea& area_to_cover) {
  const PolygonWithHoles* largest = &area_to_cover.components.front();
  for (const PolygonWithHoles& c : area_to_cover.components) {
    if (area(c) > area(*largest)) largest = &c;
  }
  Point longest(1, 0);
  double longest_len = 0;
  for (std::size_t i = 0; i < largest->outer.size(); ++i) {
    const Point e = largest->outer[(i + 1) % largest->outer.size()] - largest->outer[i];
    if (e.norm() > longest_len) {
      longest_len = e.norm();
      longest = e / e.norm();
    }
  }
  return longest;
}

std::vector<Share> shares_of(std::vector<std::vector<Ring>> groups) {
  std::vector<Share> out(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) out[g].regions = std::move(groups[g]);
  return out;
}

// Shares flown as lawnmowers over their regions, in `space` with kinematics `k` (those route() is
// called with).
class RegionStrategy : public SharingStrategy {
 public:
  RegionStrategy(std::string name, const FreeSpace& space, const Kinematics& k)
      : SharingStrategy(std::move(name)), sweeps_(&space, k) {}
  AgentPlan route(const AgentSpec& agent, const Share& share, const FreeSpace& space,
                  const PlanParams& params) const override {
    return route_regions(agent, share.regions, space, params, sweeps_);
  }

 private:
  mutable SweepCache sweeps_;
};

class VisitingOrderStrategy final : public RegionStrategy {
 public:
  // `ordered`: the pieces in visiting order; pieces are cut along their sweep direction at
  // spacing `d_ref` in `space`.
  VisitingOrderStrategy(std::vector<Piece> ordered, const FreeSpace& space, double d_ref,
                        const Kinematics& k)
      : RegionStrategy("visiting order", space, k),
        ordered_(std::move(ordered)),
        d_ref_(d_ref),
        directions_(&space, k) {}
  std::vector<Share> share(const std::vector<double>& fractions,
                           const std::vector<Point>& starts) const override {
    return shares_of(share_in_order(ordered_, fractions, starts, [&](const Ring& r) {
      return directions_.best(r, d_ref_).along;
    }));
  }

 private:
  std::vector<Piece> ordered_;
  double d_ref_;
  mutable SweepCache directions_;
};

class BandStrategy final : public RegionStrategy {
 public:
  BandStrategy(std::vector<Piece> pieces, const Point& along, const FreeSpace& space,
               const Kinematics& k)
      : RegionStrategy("bands", space, k), pieces_(std::move(pieces)), along_(along) {}
  std::vector<Share> share(const std::vector<double>& fractions,
                           const std::vector<Point>&) const override {
    return shares_of(share_in_bands(pieces_, along_, fractions));
  }

 private:
  std::vector<Piece> pieces_;
  Point along_;
};

class LaneStrategy final : public SharingStrategy {
 public:
  // `grid` over `rings`, its lanes placed; `reach` [m]: the smallest half footprint length of
  // all agents; a pair cut across goes by the side of `launch` (see share_lanes()).
  LaneStrategy(std::vector<Ring> rings, LaneGrid grid, double reach, const Point& launch)
      : SharingStrategy("lanes"),
        rings_(std::move(rings)),
        grid_(std::move(grid)),
        whole_(whole_lanes(rings_, grid_, reach)),
        reach_(reach),
        launch_(launch) {}
  std::vector<Share> share(const std::vector<double>& fractions,
                           const std::vector<Point>&) const override {
    std::vector<Share> out;
    for (LaneShare& s : share_lanes(grid_, rings_, fractions, launch_, whole_))
      out.push_back(Share{std::move(s.regions), std::move(s.sections)});
    return out;
  }
  AgentPlan route(const AgentSpec& agent, const Share& share, const FreeSpace& space,
                  const PlanParams& params) const override {
    const LaneShare lanes{share.sections, share.regions};
    return route_lanes(agent, lanes, LaneRouting{grid_, rings_, whole_, reach_}, space, params);
  }
  bool speculative() const override { return true; }

 private:
  std::vector<Ring> rings_;
  LaneGrid grid_;
  std::vector<std::optional<std::pair<double, double>>> whole_;
  double reach_;
  Point launch_;
};

}  // namespace

double reference_spacing(const std::vector<AgentSpec>& agents, const PlanParams& params) {
  double d = std::numeric_limits<double>::infinity();
  for (const AgentSpec& a : agents) d = std::min(d, sweep_spacing(a.altitude_m, params));
  return d;
}

Point mean_start(const std::vector<AgentSpec>& agents) {
  Point m = Point::Zero();
  for (const AgentSpec& a : agents) m += a.start.value_or(a.launch);
  return m / static_cast<double>(agents.size());
}

std::vector<std::unique_ptr<SharingStrategy>> sharing_strategies(
    const FreeArea& to_cover, const std::vector<Piece>& pieces,
    const std::vector<AgentSpec>& agents, const FreeSpace& space, const PlanParams& params) {
  const double d_ref = reference_spacing(agents, params);
  const Point launch = mean_start(agents);
  std::vector<std::unique_ptr<SharingStrategy>> out;
  std::vector<Piece> ordered;
  for (std::size_t i : visiting_order(pieces, launch)) ordered.push_back(pieces[i]);
  out.push_back(
      std::make_unique<VisitingOrderStrategy>(std::move(ordered), space, d_ref, params.kinematics));
  const Point longest = longest_edge_direction(to_cover);
  const Point across(-longest.y(), longest.x());
  if (agents.size() > 1) {
    for (const Point& d : {longest, across})
      out.push_back(std::make_unique<BandStrategy>(pieces, d, space, params.kinematics));
  }
  std::vector<Ring> rings;
  for (const Piece& pc : pieces) rings.push_back(pc.ring);
  double reach = std::numeric_limits<double>::infinity(), swath = reach;
  for (const AgentSpec& a : agents) {
    swath = std::min(swath, footprint_width(a.altitude_m, params));
    reach = std::min(reach, params.aspect * footprint_width(a.altitude_m, params) / 2);
  }
  for (const Point& d : {longest, across}) {
    LaneGrid grid = lane_grid(rings, d, d_ref);
    if (grid.count == 0) continue;
    place_lanes(grid, rings, swath, d_ref);
    out.push_back(std::make_unique<LaneStrategy>(rings, std::move(grid), reach, launch));
  }
  return out;
}

}  // namespace aerie::coverage
