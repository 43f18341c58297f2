#include "coverage/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>

#include "coverage/decomposition.hpp"
#include "coverage/lanes.hpp"
#include "coverage/lawnmower.hpp"
#include "coverage/sharing.hpp"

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

constexpr double kDegToRad = M_PI / 180;

double footprint(double altitude, const PlanParams& p) {
  return 2 * altitude * std::tan(p.fov_deg * kDegToRad / 2);
}

double spacing(double altitude, const PlanParams& p) {
  return max_sweep_spacing(altitude, p.fov_deg * kDegToRad, p.overlap);
}

struct Context {
  const FreeSpace& space;
  const PlanParams& params;
  double d_ref;
};

// Sweep direction of each piece at the reference spacing: pieces are split along it.
Point sweep_direction(const Ring& ring, const Context& ctx) {
  return best_sweeps(ring, ctx.d_ref, &ctx.space, ctx.params.kinematics).along;
}

// Appends a free path from the path's last point to `to` (the first point included only when
// the path is empty).
void go_to(std::vector<Point>& path, const Point& to, const FreeSpace& space,
           const FreeSpace::Ignore& ignore = {}) {
  if (path.empty()) {
    path.push_back(to);
    return;
  }
  if ((path.back() - to).norm() < 1e-9) return;
  std::vector<Point> leg = space.shortest_path(path.back(), to, ignore);
  if (leg.size() < 2) leg = {path.back(), to};  // no free path: validate_plan reports it
  path.insert(path.end(), leg.begin() + 1, leg.end());
}

// An agent's plan with its camera figures and nothing flown yet.
AgentPlan start_plan(const AgentSpec& agent, const Context& ctx) {
  AgentPlan out;
  out.id = agent.id;
  out.altitude_m = agent.altitude_m;
  out.swath_m = footprint(agent.altitude_m, ctx.params);
  out.footprint_length_m = ctx.params.aspect * out.swath_m;
  out.spacing_m = spacing(agent.altitude_m, ctx.params);
  out.launch = agent.launch;
  return out;
}

// Closes `path` at the agent's launch point and fills in the plan's figures; path[first_sweep ..
// last_sweep] is the sweep part.
void finish(AgentPlan& out, const AgentSpec& agent, std::vector<Point> path,
            std::vector<Ring> regions, std::size_t first_sweep, std::size_t last_sweep,
            const Context& ctx) {
  const Kinematics& k = ctx.params.kinematics;
  FreeSpace::Ignore launch_zone;
  if (auto o = ctx.space.obstacle_at(agent.launch)) launch_zone.insert(*o);
  go_to(path, agent.launch, ctx.space, launch_zone);
  // A waypoint in the middle of a straight stretch is dropped: the MAV need not stop there.
  std::vector<Point> kept;
  std::size_t first = first_sweep, last = last_sweep;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i != first_sweep && i != last_sweep && !kept.empty() && i + 1 < path.size() &&
        distance_to_segment(path[i], kept.back(), path[i + 1]) < 1e-6 &&
        (path[i] - kept.back()).dot(path[i + 1] - path[i]) > 0) {
      continue;
    }
    if (i == first_sweep) first = kept.size();
    if (i == last_sweep) last = kept.size();
    kept.push_back(path[i]);
  }
  first_sweep = first;
  last_sweep = last;
  out.path = std::move(kept);
  out.area_m2 = 0;
  for (const Ring& r : regions) out.area_m2 += std::abs(signed_area(r));
  out.regions = std::move(regions);
  out.length_m = path_length(out.path);
  if (first_sweep <= last_sweep) {
    const std::vector<Point> sweep(out.path.begin() + static_cast<std::ptrdiff_t>(first_sweep),
                                   out.path.begin() + static_cast<std::ptrdiff_t>(last_sweep) + 1);
    out.sweep_length_m = path_length(sweep);
    out.sweep_time_s = path_time(sweep, k);
  }
  const double climb = agent.start ? 0 : segment_time(agent.altitude_m, k);
  out.time_s = climb + path_time(out.path, k) + segment_time(agent.altitude_m, k);
}

// Flight plan of one agent over its regions.
AgentPlan route(const AgentSpec& agent, std::vector<Ring> regions, const Context& ctx) {
  AgentPlan out = start_plan(agent, ctx);
  const double reach = out.footprint_length_m / 2;
  const Kinematics& k = ctx.params.kinematics;

  // Merge the agent's own neighbouring pieces where their union is convex: one lawnmower over
  // the union has no more sweeps and fewer transits.
  regions =
      merge_convex(std::move(regions), [](const Ring&, const Ring&, const Ring&) { return true; });

  const Point start = agent.start.value_or(agent.launch);
  FreeSpace::Ignore start_zone;
  if (auto o = ctx.space.obstacle_at(start)) start_zone.insert(*o);

  std::vector<Point> path{start};
  std::size_t first_sweep = SIZE_MAX, last_sweep = 0;
  std::vector<char> done(regions.size(), 0);
  std::vector<Sweeps> sweeps;
  for (const Ring& r : regions)
    sweeps.push_back(best_sweeps(r, out.spacing_m, &ctx.space, k, reach));
  for (std::size_t n = 0; n < regions.size(); ++n) {
    // Next: the region and variant whose first waypoint is nearest.
    std::size_t bi = 0;
    int bv = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < regions.size(); ++i) {
      if (done[i] || sweeps[i].lines.empty()) continue;
      for (int v = 0; v < 4; ++v) {
        const std::vector<Point> lp = lawnmower_path(sweeps[i], v);
        const double d = (lp.front() - path.back()).norm();
        if (d < bd) {
          bd = d;
          bi = i;
          bv = v;
        }
      }
    }
    if (!std::isfinite(bd)) break;
    done[bi] = 1;
    const std::vector<Point> lp = lawnmower_path(sweeps[bi], bv);
    go_to(path, lp.front(), ctx.space, path.size() == 1 ? start_zone : FreeSpace::Ignore{});
    first_sweep = std::min(first_sweep, path.size() - 1);
    for (std::size_t i = 1; i < lp.size(); ++i) {
      // Inside the convex region a straight leg is free; elsewhere (sweep extensions) check.
      if (in_ring(regions[bi], path.back(), 1e-6) && in_ring(regions[bi], lp[i], 1e-6)) {
        path.push_back(lp[i]);
      } else {
        go_to(path, lp[i], ctx.space);
      }
    }
    last_sweep = path.size() - 1;
    out.sweeps += sweeps[bi].count;
  }
  finish(out, agent, std::move(path), std::move(regions), first_sweep, last_sweep, ctx);
  return out;
}

// An agent's plan with the lanes of `share` on `grid` (see lanes.hpp), flown boustrophedon from
// the end of the first or last lane nearest its start; the variant with the shortest legs from
// its start and back to its launch point wins.
// `whole` and the lane intervals are for the smallest `reach` (half footprint length) of all
// agents.
AgentPlan route_lanes(const AgentSpec& agent, const LaneShare& share, const LaneGrid& grid,
                      const std::vector<Ring>& pieces,
                      const std::vector<std::optional<std::pair<double, double>>>& whole,
                      double reach, const Context& ctx) {
  AgentPlan out = start_plan(agent, ctx);
  std::vector<std::pair<Point, Point>> rows;
  // The same rows split where the lane crosses a gap in what it must see (a keep-out across
  // it), the lane of each part.
  constexpr std::size_t kMaxParts = 8;  // ordered by Held-Karp up to this many
  std::vector<std::pair<Point, Point>> parts;
  const bool few = share.sections.size() <= kMaxParts;
  for (const LaneSection& s : share.sections) {
    const bool all = s.lo <= -1e299 && s.hi >= 1e299;
    if (auto iv =
            all ? whole[static_cast<std::size_t>(s.lane)] : lane_interval(pieces, grid, s, reach)) {
      const Point c = grid.across * grid.lane(s.lane);
      rows.emplace_back(c + grid.along * iv->first, c + grid.along * iv->second);
      double from = iv->first;
      if (few && !grid.core.empty()) {
        for (const auto& gap : lane_gaps(grid, s.lane)) {
          const double g_lo = std::max(gap.first, s.lo), g_hi = std::min(gap.second, s.hi);
          if (g_hi - g_lo <= 2 * reach || g_lo - reach <= from || g_hi + reach >= iv->second)
            continue;
          if (lane_interval(pieces, grid, LaneSection{s.lane, g_lo, g_hi}, reach)) continue;
          parts.emplace_back(c + grid.along * from, c + grid.along * (g_lo - reach));
          from = g_hi + reach;
        }
      }
      parts.emplace_back(c + grid.along * from, c + grid.along * iv->second);
    }
  }
  const Point start = agent.start.value_or(agent.launch);
  std::vector<Point> order;
  double best = std::numeric_limits<double>::infinity();
  if (!parts.empty() && parts.size() <= kMaxParts) {
    // Few parts: the order and directions with the shortest straight transits (Held-Karp).
    const std::size_t m = parts.size(), full = (std::size_t{1} << m) - 1;
    auto end_of = [&](std::size_t i, int d) { return d ? parts[i].first : parts[i].second; };
    auto begin_of = [&](std::size_t i, int d) { return d ? parts[i].second : parts[i].first; };
    std::vector<double> f((full + 1) * m * 2, std::numeric_limits<double>::infinity());
    std::vector<int> prev((full + 1) * m * 2, -1);
    auto at = [&](std::size_t mask, std::size_t i, int d) { return (mask * m + i) * 2 + d; };
    for (std::size_t i = 0; i < m; ++i) {
      for (int d = 0; d < 2; ++d)
        f[at(std::size_t{1} << i, i, d)] = (begin_of(i, d) - start).norm();
    }
    for (std::size_t mask = 1; mask <= full; ++mask) {
      for (std::size_t i = 0; i < m; ++i) {
        if (!(mask >> i & 1)) continue;
        for (int d = 0; d < 2; ++d) {
          const double v = f[at(mask, i, d)];
          if (!std::isfinite(v)) continue;
          for (std::size_t j = 0; j < m; ++j) {
            if (mask >> j & 1) continue;
            for (int e = 0; e < 2; ++e) {
              const double w = v + (begin_of(j, e) - end_of(i, d)).norm();
              const std::size_t to = at(mask | std::size_t{1} << j, j, e);
              if (w < f[to] - 1e-9) {
                f[to] = w;
                prev[to] = static_cast<int>(i * 2 + static_cast<std::size_t>(d));
              }
            }
          }
        }
      }
    }
    std::size_t bi = 0;
    int bd = 0;
    for (std::size_t i = 0; i < m; ++i) {
      for (int d = 0; d < 2; ++d) {
        const double v = f[at(full, i, d)] + (end_of(i, d) - agent.launch).norm();
        if (v < best - 1e-9) {
          best = v;
          bi = i;
          bd = d;
        }
      }
    }
    std::vector<std::pair<std::size_t, int>> seq;
    for (std::size_t mask = full;;) {
      seq.emplace_back(bi, bd);
      const int p = prev[at(mask, bi, bd)];
      mask &= ~(std::size_t{1} << bi);
      if (p < 0) break;
      bi = static_cast<std::size_t>(p) / 2;
      bd = p % 2;
    }
    std::reverse(seq.begin(), seq.end());
    for (const auto& [i, d] : seq) {
      order.push_back(begin_of(i, d));
      order.push_back(end_of(i, d));
    }
  } else {
    for (int v = 0; v < 4 && !rows.empty(); ++v) {
      Sweeps sw;
      sw.lines = rows;
      const std::vector<Point> lp = lawnmower_path(sw, v);
      const double d = (lp.front() - start).norm() + (lp.back() - agent.launch).norm();
      if (d < best - 1e-9) {
        best = d;
        order = lp;
      }
    }
  }
  FreeSpace::Ignore start_zone;
  if (auto o = ctx.space.obstacle_at(start)) start_zone.insert(*o);
  std::vector<Point> path{start};
  std::size_t first_sweep = SIZE_MAX, last_sweep = 0;
  for (std::size_t i = 0; i + 1 < order.size(); i += 2) {
    for (const Point& w : lane_waypoints(order[i], order[i + 1], ctx.space, grid.spacing / 2)) {
      go_to(path, w, ctx.space, path.size() == 1 ? start_zone : FreeSpace::Ignore{});
      first_sweep = std::min(first_sweep, path.size() - 1);
    }
    last_sweep = path.size() - 1;
  }
  out.sweeps = static_cast<int>(rows.size());
  finish(out, agent, std::move(path), share.regions, first_sweep, last_sweep, ctx);
  return out;
}

void summarize(Plan& plan) {
  plan.makespan_s = 0;
  plan.total_length_m = 0;
  plan.sweep_makespan_s = 0;
  plan.total_sweep_length_m = 0;
  double sum = 0;
  for (const AgentPlan& a : plan.agents) {
    plan.makespan_s = std::max(plan.makespan_s, a.time_s);
    plan.total_length_m += a.length_m;
    plan.sweep_makespan_s = std::max(plan.sweep_makespan_s, a.sweep_time_s);
    plan.total_sweep_length_m += a.sweep_length_m;
    sum += a.time_s;
  }
  const double mean = plan.agents.empty() ? 0 : sum / static_cast<double>(plan.agents.size());
  plan.imbalance = mean > 0 ? plan.makespan_s / mean : 1;
}

// Agent for group g, chosen to keep launch-to-share distances small (exhaustive up to 8 agents).
std::vector<std::size_t> assign(const std::vector<AgentSpec>& agents,
                                const std::vector<Point>& group_centers) {
  const std::size_t n = agents.size();
  std::vector<std::size_t> perm(n), best;
  std::iota(perm.begin(), perm.end(), 0);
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
  if (agents < 1 || agents > 16) {
    throw PlanError("number of agents must be 1..16, got " + std::to_string(agents));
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
  double d_ref = std::numeric_limits<double>::infinity();
  for (const AgentSpec& a : agents) d_ref = std::min(d_ref, spacing(a.altitude_m, params));
  const Context ctx{space, params, d_ref};
  const Kinematics& k = params.kinematics;

  Plan plan;
  plan.area = to_cover;
  // 1. Convex regions, the cheapest decomposition of each component.
  std::vector<Piece> pieces;
  std::vector<std::string> methods;
  for (const PolygonWithHoles& c : to_cover.components) {
    const Decomposition dec = convex_decomposition(c, [&](const std::vector<Ring>& parts) {
      double t = 0;
      for (const Ring& r : parts) {
        t += path_time(lawnmower_path(best_sweeps(r, d_ref, &space, k), 0), k) +
             segment_time(2 * d_ref, k);
      }
      return t;
    });
    methods.push_back(dec.method);
    for (const Ring& r : dec.pieces) pieces.push_back(make_piece(r));
  }
  for (const std::string& m : methods) {
    if (plan.decomposition.find(m) == std::string::npos) {
      plan.decomposition += (plan.decomposition.empty() ? "" : "; ") + m;
    }
  }

  // 2. A visiting order from the agents' mean start.
  Point mean_start = Point::Zero();
  for (const AgentSpec& a : agents) mean_start += a.start.value_or(a.launch);
  mean_start /= static_cast<double>(agents.size());
  std::vector<Piece> ordered;
  for (std::size_t i : visiting_order(pieces, mean_start)) ordered.push_back(pieces[i]);

  // 3. Share. A strategy cuts the pieces into one group per agent holding given fractions of the
  // area: along the visiting order (cutting the piece where a share ends), or in parallel bands.
  // Groups go to agents by distance from their start; the fractions start at the agents' coverage
  // rates (sweep spacing) and are corrected by measured flight times until balanced. The
  // strategy with the shortest makespan wins.
  const std::size_t n = agents.size();
  using Strategy = std::function<std::vector<std::vector<Ring>>(const std::vector<double>&,
                                                                const std::vector<Point>&)>;
  // How group g's plan is made from its regions (by default: lawnmowers over its pieces).
  using Router = std::function<AgentPlan(const AgentSpec&, std::size_t, std::vector<Ring>)>;
  const Router by_pieces = [&](const AgentSpec& a, std::size_t, std::vector<Ring> regions) {
    return route(a, std::move(regions), ctx);
  };
  std::vector<std::pair<std::string, Strategy>> strategies;
  std::vector<Router> routers;
  strategies.emplace_back(
      "visiting order", [&](const std::vector<double>& f, const std::vector<Point>& starts) {
        return share_in_order(ordered, f, starts,
                              [&](const Ring& r) { return sweep_direction(r, ctx); });
      });
  if (n > 1) {
    // Bands along the longest edge of the largest component, and across it.
    const Point longest = longest_edge_direction(to_cover);
    const std::vector<Point> directions{longest, Point(-longest.y(), longest.x())};
    for (const Point& d : directions) {
      strategies.emplace_back("bands",
                              [&, d](const std::vector<double>& f, const std::vector<Point>&) {
                                return share_in_bands(pieces, d, f);
                              });
    }
  }

  routers.assign(strategies.size(), by_pieces);
  const std::size_t first_lanes = strategies.size();
  // Lanes on one grid over all pieces, along the longest edge of the largest component and
  // across it, shared by whole pairs of lanes (see lanes.hpp).
  std::vector<Ring> rings;
  for (const Piece& pc : pieces) rings.push_back(pc.ring);
  {
    const Point longest = longest_edge_direction(to_cover);
    double reach = std::numeric_limits<double>::infinity(), swath = reach;
    for (const AgentSpec& a : agents) {
      swath = std::min(swath, footprint(a.altitude_m, params));
      reach = std::min(reach, params.aspect * footprint(a.altitude_m, params) / 2);
    }
    for (const Point& d : {longest, Point(-longest.y(), longest.x())}) {
      auto grid = std::make_shared<LaneGrid>(lane_grid(rings, d, d_ref));
      if (grid->count == 0) continue;
      place_lanes(*grid, rings, swath, d_ref);
      auto shares = std::make_shared<std::vector<LaneShare>>();
      auto whole = std::make_shared<const std::vector<std::optional<std::pair<double, double>>>>(
          whole_lanes(rings, *grid, reach));
      strategies.emplace_back("lanes", [&, grid, shares, whole](const std::vector<double>& f,
                                                                const std::vector<Point>&) {
        *shares = share_lanes(*grid, rings, f, mean_start, *whole);
        std::vector<std::vector<Ring>> groups;
        for (const LaneShare& sh : *shares) groups.push_back(sh.regions);
        return groups;
      });
      routers.push_back(
          [&, grid, shares, whole, reach](const AgentSpec& a, std::size_t g, std::vector<Ring>) {
            return route_lanes(a, (*shares)[g], *grid, rings, *whole, reach, ctx);
          });
    }
  }

  // A lanes share can leave an agent without a lane, or (not seen) lose area: not used then.
  Plan best;
  best.makespan_s = std::numeric_limits<double>::infinity();
  std::size_t best_si = SIZE_MAX;
  for (std::size_t si = 0; si < strategies.size(); ++si) {
    const auto& [name, split] = strategies[si];
    const Router& router = routers[si];
    auto usable = [&](const Plan& trial) {
      if (si < first_lanes) return true;
      double sum = 0;
      for (const AgentPlan& a : trial.agents) sum += a.area_m2;
      return std::abs(sum - to_cover.area_m2) <= 1e-9 * to_cover.area_m2 &&
             std::all_of(trial.agents.begin(), trial.agents.end(),
                         [](const AgentPlan& a) { return a.sweeps > 0; });
    };
    std::vector<Point> starts(n, mean_start);
    const std::vector<double> equal(n, 1.0 / static_cast<double>(n));
    std::vector<Point> centers;
    for (const auto& g : split(equal, starts)) {
      Point c = Point::Zero();
      double a = 0;
      for (const Ring& r : g) {
        const double ar = std::abs(signed_area(r));
        c += centroid(r) * ar;
        a += ar;
      }
      centers.push_back(a > 0 ? Point(c / a) : mean_start);
    }
    const std::vector<std::size_t> who = assign(agents, centers);
    std::vector<double> fractions(n);
    double rate_sum = 0;
    for (std::size_t g = 0; g < n; ++g) {
      fractions[g] = spacing(agents[who[g]].altitude_m, params);
      rate_sum += fractions[g];
      starts[g] = agents[who[g]].start.value_or(agents[who[g]].launch);
    }
    for (double& f : fractions) f /= rate_sum;
    // Stops when balanced, or when five rounds in a row found nothing better.
    double strategy_best = std::numeric_limits<double>::infinity();
    std::vector<double> best_fractions = fractions;
    int stale = 0;
    for (int iter = 0; iter < (n == 1 ? 1 : 30) && stale < 5; ++iter) {
      const auto groups = split(fractions, starts);
      Plan trial;
      for (std::size_t g = 0; g < n; ++g) {
        trial.agents.push_back(router(agents[who[g]], g, groups[g]));
      }
      summarize(trial);
      if (!usable(trial)) trial.makespan_s = std::numeric_limits<double>::infinity();
      // Gains below 0.1 % (sweep counts being whole numbers, times move in steps) count as none.
      stale = trial.makespan_s < strategy_best * (1 - 1e-3) ? 0 : stale + 1;
      strategy_best = std::min(strategy_best, trial.makespan_s);
      if (trial.makespan_s < best.makespan_s - 1e-9) {
        best = trial;
        best.strategy = name;
        best_si = si;
        best_fractions = fractions;
      }
      if (trial.imbalance < 1.002) break;
      double mean = 0;
      for (const AgentPlan& ap : trial.agents) mean += ap.time_s;
      mean /= static_cast<double>(n);
      // Balancing rarely brings the makespan far below the mean time: lanes (tried after the
      // others) give up when their mean is well above the best makespan so far.
      if (si >= first_lanes && mean > 1.1 * best.makespan_s) break;
      // Move share from slow agents to fast ones, damped.
      std::vector<double> next(n);
      double sum = 0;
      for (std::size_t g = 0; g < n; ++g) {
        next[g] = fractions[g] * std::pow(mean / std::max(1e-3, trial.agents[g].time_s), 0.7);
        sum += next[g];
      }
      for (std::size_t g = 0; g < n; ++g) fractions[g] = next[g] / sum;
    }
    // Sweep counts are whole numbers, so the correction above can stall between two of them:
    // then move share from the slowest agent to the fastest in shrinking steps while it helps.
    if (n > 1 && best_si == si && best.imbalance > 1.01) {
      std::vector<double> f = best_fractions;
      double step = 0.1;
      Plan current = best;
      for (int tries = 0; tries < 24 && step > 0.004; ++tries) {
        std::size_t slow = 0, fast = 0;
        for (std::size_t g = 0; g < n; ++g) {
          if (current.agents[g].time_s > current.agents[slow].time_s) slow = g;
          if (current.agents[g].time_s < current.agents[fast].time_s) fast = g;
        }
        std::vector<double> trial_f = f;
        const double moved = step * trial_f[slow];
        trial_f[slow] -= moved;
        trial_f[fast] += moved;
        const auto groups = split(trial_f, starts);
        Plan trial;
        for (std::size_t g = 0; g < n; ++g) {
          trial.agents.push_back(router(agents[who[g]], g, groups[g]));
        }
        summarize(trial);
        if (usable(trial) && trial.makespan_s < current.makespan_s - 1e-6) {
          f = trial_f;
          current = trial;
          if (trial.makespan_s < best.makespan_s - 1e-9) {
            best = trial;
            best.strategy = name;
          }
        } else {
          step /= 2;
        }
      }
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
  const Arena arena = snapped(input);
  std::vector<Ring> covered;
  for (const Swath& s : flown) {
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
    FreeSpace::Ignore launch_zone;
    if (auto o = space.obstacle_at(a.launch)) launch_zone.insert(*o);
    FreeSpace::Ignore start_zone;
    if (!a.path.empty()) {
      if (auto o = space.obstacle_at(a.path.front())) start_zone.insert(*o);
    }
    for (std::size_t i = 1; i < a.path.size(); ++i) {
      FreeSpace::Ignore ignore = i == 1 ? start_zone : FreeSpace::Ignore{};
      if (i + 1 == a.path.size()) ignore.insert(launch_zone.begin(), launch_zone.end());
      if (!space.segment_free(a.path[i - 1], a.path[i], ignore)) {
        problems.push_back("agent " + std::to_string(a.id) + ": path segment " + std::to_string(i) +
                           " crosses an obstacle");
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
