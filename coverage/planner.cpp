#include "coverage/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "coverage/balancing.hpp"
#include "coverage/decomposition.hpp"
#include "coverage/lawnmower.hpp"
#include "coverage/segment_check.hpp"
#include "coverage/sharing.hpp"
#include "coverage/strategies.hpp"

namespace aerie::coverage {
namespace {

// Decompose: the convex pieces of every component of `to_cover`, each component's decomposition
// the one with the shortest lawnmower flight time at the agents' smallest sweep spacing (plus a
// turn per piece); the methods used are listed in `methods`.
std::vector<Piece> decompose(const FreeArea& to_cover, const FreeSpace& space,
                             const std::vector<AgentSpec>& agents, const PlanParams& params,
                             std::string& methods) {
  const double d_ref = reference_spacing(agents, params);
  const Kinematics& k = params.kinematics;
  SweepCache sweeps(&space, k);
  std::vector<Piece> pieces;
  for (const PolygonWithHoles& c : to_cover.components) {
    const Decomposition dec = convex_decomposition(c, [&](const std::vector<Ring>& parts) {
      double t = 0;
      for (const Ring& r : parts) {
        t += path_time(lawnmower_path(sweeps.best(r, d_ref), 0), k) + segment_time(2 * d_ref, k);
      }
      return t;
    });
    if (methods.find(dec.method) == std::string::npos)
      methods += (methods.empty() ? "" : "; ") + dec.method;
    for (const Ring& r : dec.pieces) pieces.push_back(make_piece(r));
  }
  return pieces;
}

// Agent for group g, chosen to keep launch-to-share distances small (exhaustive up to 8 agents).
std::vector<std::size_t> assign(const std::vector<AgentSpec>& agents,
                                const std::vector<Point>& group_centers) {
  const std::size_t n = agents.size();
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<std::size_t> best = perm;
  auto cost = [&](const std::vector<std::size_t>& p) {
    double c = 0;
    for (std::size_t g = 0; g < n; ++g) {
      c += (agents[p[g]].start.value_or(agents[p[g]].launch) - group_centers[g]).norm();
    }
    return c;
  };
  if (n <= 8) {
    double bc = std::numeric_limits<double>::infinity();
    do {
      const double c = cost(perm);
      if (c < bc - 1e-9) {
        bc = c;
        best = perm;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    return best;
  }
  std::vector<char> used(n, 0);
  best.assign(n, 0);
  for (std::size_t g = 0; g < n; ++g) {
    double bd = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < n; ++a) {
      const double d = (agents[a].start.value_or(agents[a].launch) - group_centers[g]).norm();
      if (!used[a] && d < bd) {
        bd = d;
        best[g] = a;
      }
    }
    used[best[g]] = 1;
  }
  return best;
}

// Share g's agent: the shares for equal fractions go to the agents nearest them (assign()).
std::vector<std::size_t> agents_of_shares(const SharingStrategy& strategy,
                                          const std::vector<AgentSpec>& agents) {
  const std::size_t n = agents.size();
  const Point mean = mean_start(agents);
  std::vector<Point> centers;
  for (const Share& s : strategy.share(std::vector<double>(n, 1.0 / static_cast<double>(n)),
                                       std::vector<Point>(n, mean))) {
    Point c = Point::Zero();
    double a = 0;
    for (const Ring& r : s.regions) {
      const double ar = std::abs(signed_area(r));
      c += centroid(r) * ar;
      a += ar;
    }
    centers.push_back(a > 0 ? Point(c / a) : mean);
  }
  return assign(agents, centers);
}

// Share, route and check with one strategy: the shares start at the agents' coverage rates
// (sweep spacing) and are balanced by measured flight times; a plan that loses area or leaves
// an agent without a sweep is not used. Only a plan better than `incumbent_s` [s] is returned.
Balanced plan_with(const SharingStrategy& strategy, const FreeArea& to_cover,
                   const std::vector<AgentSpec>& agents, const FreeSpace& space,
                   const PlanParams& params, double incumbent_s) {
  const std::size_t n = agents.size();
  const std::vector<std::size_t> who = agents_of_shares(strategy, agents);
  std::vector<Point> starts(n);
  std::vector<double> fractions(n);
  double rate_sum = 0;
  for (std::size_t g = 0; g < n; ++g) {
    const AgentSpec& a = agents[who[g]];
    fractions[g] = sweep_spacing(a.altitude_m, params);
    rate_sum += fractions[g];
    starts[g] = a.start.value_or(a.launch);
  }
  for (double& f : fractions) f /= rate_sum;
  auto usable = [&](const Plan& trial) {
    if (!strategy.speculative()) return true;
    double sum = 0;
    for (const AgentPlan& a : trial.agents) sum += a.area_m2;
    return std::abs(sum - to_cover.area_m2) <= 1e-9 * to_cover.area_m2 &&
           std::all_of(trial.agents.begin(), trial.agents.end(),
                       [](const AgentPlan& a) { return a.sweeps > 0; });
  };
  const TrialPlan trial_plan = [&](const std::vector<double>& f) {
    const std::vector<Share> shares = strategy.share(f, starts);
    Plan trial;
    for (std::size_t g = 0; g < n; ++g)
      trial.agents.push_back(strategy.route(agents[who[g]], shares[g], space, params));
    summarize(trial);
    if (!usable(trial)) trial.makespan_s = std::numeric_limits<double>::infinity();
    return trial;
  };
  return balance(fractions, trial_plan, BalanceOptions{incumbent_s, strategy.speculative()});
}

// [m] how far a leg may stray into an obstacle or out of the arena: waypoints on an obstacle's edge
// are computed in floating point.
constexpr double kLegTolerance = 1e-6;

// The obstacle of `space` whose interior holds p (exactly), if any.
std::optional<std::size_t> obstacle_holding(const Point& p, const FreeSpace& space) {
  for (std::size_t i = 0; i < space.obstacles().size(); ++i) {
    if (strictly_inside(p, space.obstacles()[i])) return i;
  }
  return std::nullopt;
}

// Agents' points on the same grid as the snapped arena (see arena.hpp).
std::vector<AgentSpec> snapped(std::vector<AgentSpec> agents) {
  auto snap = [](Point& p) {
    p.x() = std::round(p.x() * 1e3) / 1e3;
    p.y() = std::round(p.y() * 1e3) / 1e3;
  };
  for (AgentSpec& a : agents) {
    snap(a.launch);
    if (a.start) snap(*a.start);
  }
  return agents;
}

}  // namespace

void check_params(const PlanParams& p, int agents) {
  if (agents < 1 || agents > kMaxAgents) {
    throw PlanError("number of agents must be 1.." + std::to_string(kMaxAgents) + ", got " +
                    std::to_string(agents));
  }
  if (!(p.fov_deg > 0 && p.fov_deg < 180)) {
    throw PlanError("field of view must be in (0, 180) degrees, got " + std::to_string(p.fov_deg));
  }
  if (!(p.aspect > 0 && p.aspect <= 1)) {
    throw PlanError("footprint aspect must be in (0, 1], got " + std::to_string(p.aspect));
  }
  if (!(p.overlap >= 0 && p.overlap < 1)) {
    throw PlanError("overlap must be in [0, 1), got " + std::to_string(p.overlap));
  }
  if (!(p.kinematics.speed > 0) || !(p.kinematics.acceleration > 0)) {
    throw PlanError("speed and acceleration must be positive");
  }
  if (!(p.altitude_m > 0)) throw PlanError("altitude must be positive");
  if (!(p.altitude_step_m >= 0)) throw PlanError("altitude step must not be negative");
}

void check_arena(const Arena& arena) {
  std::size_t vertices = arena.boundary.outer.size();
  for (const Ring& h : arena.boundary.holes) vertices += h.size();
  for (const Keepout& k : arena.keepouts) vertices += k.ring.size();
  if (vertices > kMaxArenaVertices) {
    throw PlanError("the arena has " + std::to_string(vertices) +
                    " vertices (outer ring, holes and keep-outs); the planner takes at most " +
                    std::to_string(kMaxArenaVertices));
  }
  auto finite_ring = [](const Ring& r, const std::string& what) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!r[i].allFinite())
        throw PlanError(what + ", vertex " + std::to_string(i) + ": a coordinate is not finite");
    }
  };
  finite_ring(arena.boundary.outer, "the arena's outer ring");
  for (std::size_t i = 0; i < arena.boundary.holes.size(); ++i)
    finite_ring(arena.boundary.holes[i], "hole " + std::to_string(i));
  for (const Keepout& k : arena.keepouts) finite_ring(k.ring, "keep-out '" + k.name + "'");
  if (arena.boundary.outer.empty()) throw PlanError("the arena has no outer ring");
  const Box box = box_of(arena.boundary.outer);
  const double east = box.x1 - box.x0, north = box.y1 - box.y0;
  if (east > kMaxArenaExtent || north > kMaxArenaExtent) {
    throw PlanError("the arena is " + std::to_string(static_cast<long long>(std::ceil(east))) +
                    " m east by " + std::to_string(static_cast<long long>(std::ceil(north))) +
                    " m north; the planner takes at most " +
                    std::to_string(static_cast<long long>(kMaxArenaExtent)) + " m across");
  }
}

void check_agents(const std::vector<AgentSpec>& agents, const Point& lo, const Point& hi) {
  std::vector<int> ids;
  for (const AgentSpec& a : agents) {
    const std::string who = "agent " + std::to_string(a.id);
    if (a.id < 1 || a.id > 999)
      throw PlanError("agent id " + std::to_string(a.id) + " is not 1..999");
    if (std::find(ids.begin(), ids.end(), a.id) != ids.end())
      throw PlanError(who + " is listed twice");
    ids.push_back(a.id);
    if (!std::isfinite(a.altitude_m) || !(a.altitude_m > 0))
      throw PlanError(who + ": altitude " + std::to_string(a.altitude_m) + " m is not positive");
    auto near = [&](const Point& p, const char* what) {
      if (!p.allFinite())
        throw PlanError(who + ": " + what + " (" + std::to_string(p.x()) + ", " +
                        std::to_string(p.y()) + ") is not finite");
      const double out = std::max({lo.x() - p.x(), p.x() - hi.x(), lo.y() - p.y(), p.y() - hi.y()});
      if (out > kMaxAgentOffset)
        throw PlanError(who + ": " + what + " (" + std::to_string(p.x()) + ", " +
                        std::to_string(p.y()) + ") is " + std::to_string(out) +
                        " m outside the arena; at most " +
                        std::to_string(static_cast<long long>(kMaxAgentOffset)) + " m is allowed");
    };
    near(a.launch, "launch point");
    if (a.start) near(*a.start, "start");
  }
}

std::vector<AgentSpec> default_agents(const Arena& arena, int n, const PlanParams& params,
                                      const std::vector<double>& altitudes) {
  check_params(params, n);
  if (altitudes.size() > 1 && altitudes.size() != static_cast<std::size_t>(n)) {
    throw PlanError("give one altitude or one per agent (" + std::to_string(n) + "), not " +
                    std::to_string(altitudes.size()));
  }
  Point fallback = arena.boundary.outer.front();
  for (const Point& p : arena.boundary.outer) {
    if (p.x() + p.y() < fallback.x() + fallback.y()) fallback = p;
  }
  std::vector<AgentSpec> out;
  for (int i = 0; i < n; ++i) {
    AgentSpec a;
    a.id = i + 1;
    a.altitude_m = altitudes.size() == 1 ? altitudes[0] + i * params.altitude_step_m
                   : altitudes.empty()   ? params.altitude_m + i * params.altitude_step_m
                                         : altitudes[static_cast<std::size_t>(i)];
    if (!(a.altitude_m > 0))
      throw PlanError("altitude of agent " + std::to_string(a.id) + " must be positive");
    auto it = arena.launches.find(a.id);
    a.launch = it != arena.launches.end() ? it->second : fallback;
    out.push_back(a);
  }
  return out;
}

FreeSpace flyable_space(const Arena& input) {
  const Arena arena = snapped(input);
  std::vector<Ring> obstacles = arena.boundary.holes;
  for (const Keepout& k : arena.keepouts) obstacles.push_back(k.ring);
  return FreeSpace(arena.boundary.outer, std::move(obstacles));
}

Plan plan_area(const FreeArea& to_cover, const FreeSpace& space,
               const std::vector<AgentSpec>& agents, const PlanParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  check_params(params, static_cast<int>(agents.size()));
  const Box bounds = box_of(space.boundary());
  check_agents(agents, Point(bounds.x0, bounds.y0), Point(bounds.x1, bounds.y1));
  Plan plan;
  plan.area = to_cover;
  const std::vector<Piece> pieces = decompose(to_cover, space, agents, params, plan.decomposition);
  Plan best;
  best.makespan_s = std::numeric_limits<double>::infinity();
  for (const auto& strategy : sharing_strategies(to_cover, pieces, agents, space, params)) {
    Balanced balanced = plan_with(*strategy, to_cover, agents, space, params, best.makespan_s);
    if (balanced.improved) {
      best = std::move(balanced.plan);
      best.strategy = strategy->name();
    }
  }
  plan.strategy = best.strategy;
  std::sort(best.agents.begin(), best.agents.end(),
            [](const AgentPlan& a, const AgentPlan& b) { return a.id < b.id; });
  plan.agents = std::move(best.agents);
  summarize(plan);
  plan.planning_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

Plan plan_coverage(const Arena& input, const std::vector<AgentSpec>& agents,
                   const PlanParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  check_params(params, static_cast<int>(agents.size()));
  check_arena(input);
  const Arena arena = snapped(input);
  std::vector<std::string> warnings;
  const FreeArea free = compute_free_area(arena, &warnings);
  Plan plan = plan_area(free, flyable_space(arena), snapped(agents), params);
  plan.warnings = std::move(warnings);
  plan.planning_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

std::vector<Swath> agent_swaths(const AgentPlan& agent, std::size_t upto) {
  std::vector<Swath> out;
  for (std::size_t i = 1; i < agent.path.size() && i < upto; ++i) {
    out.push_back(Swath{agent.path[i - 1], agent.path[i], agent.swath_m, agent.footprint_length_m});
  }
  return out;
}

std::vector<Swath> plan_swaths(const Plan& plan) {
  std::vector<Swath> out;
  for (const AgentPlan& a : plan.agents) {
    const auto s = agent_swaths(a, a.path.size());
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

Plan replan_remaining(const Arena& input, const std::vector<Swath>& flown,
                      const std::vector<AgentSpec>& alive, const PlanParams& params) {
  check_params(params, static_cast<int>(alive.size()));
  check_arena(input);
  const Arena arena = snapped(input);
  if (arena.boundary.outer.empty()) throw PlanError("the arena has no outer ring");
  const Box bounds = box_of(arena.boundary.outer);
  check_agents(alive, Point(bounds.x0, bounds.y0), Point(bounds.x1, bounds.y1));
  std::vector<Ring> covered;
  for (const Swath& s : flown) {
    if (!s.a.allFinite() || !s.b.allFinite() || !std::isfinite(s.width))
      throw PlanError("a flown swath has a non-finite end or width");
    if ((s.b - s.a).norm() > 1e-9) covered.push_back(swath_polygon(s));
  }
  const FreeArea free = compute_free_area(arena);
  // Slivers thinner than a millimetre are left: they are below any camera's resolution.
  const FreeArea left = subtract(free, covered, 1e-3);
  if (left.components.empty()) {
    Plan done;
    done.area = left;
    for (const AgentSpec& a : alive) {
      AgentPlan p;
      p.id = a.id;
      p.altitude_m = a.altitude_m;
      p.launch = a.launch;
      p.path = {a.start.value_or(a.launch), a.launch};
      done.agents.push_back(p);
    }
    return done;
  }
  return plan_area(left, flyable_space(arena), snapped(alive), params);
}

std::vector<std::string> validate_plan(const Plan& plan, const FreeSpace& space) {
  std::vector<std::string> problems;
  std::vector<Ring> all;
  for (const AgentPlan& a : plan.agents) {
    for (const Ring& r : a.regions) {
      if (!is_convex(r, kConvexTolerance))
        problems.push_back("agent " + std::to_string(a.id) + ": a region is not convex");
      all.push_back(r);
    }
    if (a.path.empty()) continue;
    const std::optional<std::size_t> launch_zone = obstacle_holding(a.launch, space);
    const std::optional<std::size_t> start_zone = obstacle_holding(a.path.front(), space);
    for (std::size_t i = 1; i < a.path.size(); ++i) {
      const Point& from = a.path[i - 1];
      const Point& to = a.path[i];
      const std::string leg =
          "agent " + std::to_string(a.id) + ": path segment " + std::to_string(i);
      if (segment_leaves(from, to, space.boundary(), kLegTolerance))
        problems.push_back(leg + " leaves the arena");
      for (std::size_t o = 0; o < space.obstacles().size(); ++o) {
        if ((i == 1 && start_zone == o) || (i + 1 == a.path.size() && launch_zone == o)) continue;
        if (!box_of(space.obstacles()[o]).meets(from, to, kLegTolerance)) continue;
        if (segment_enters(from, to, space.obstacles()[o], kLegTolerance)) {
          problems.push_back(leg + " crosses an obstacle");
          break;
        }
      }
    }
  }
  double sum = 0;
  for (const Ring& r : all) sum += std::abs(signed_area(r));
  if (std::abs(sum - plan.area.area_m2) > 1e-9 * plan.area.area_m2) {
    problems.push_back("regions cover " + std::to_string(sum) + " m^2 of " +
                       std::to_string(plan.area.area_m2) + " m^2");
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      if (!convex_interiors_disjoint(all[i], all[j], kConvexTolerance)) {
        problems.push_back("regions " + std::to_string(i) + " and " + std::to_string(j) +
                           " overlap");
      }
    }
  }
  return problems;
}

}  // namespace aerie::coverage
