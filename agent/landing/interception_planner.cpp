#include "agent/landing/interception_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace aerie::landing {
namespace {

bool finite(const KinematicState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite();
}

}  // namespace

double Plan::duration() const {
  double d = 0;
  for (const MotionPrimitive& m : segments) d += m.duration();
  return d;
}

KinematicState Plan::at(double t) const {
  double start = 0;
  for (const MotionPrimitive& m : segments) {
    if (t <= start + m.duration()) return m.state(std::max(t - start, 0.0));
    start += m.duration();
  }
  KinematicState end = segments.back().state(segments.back().duration());
  end.position += end.velocity * (t - start);
  end.acceleration.setZero();
  return end;
}

InterceptionPlanner::InterceptionPlanner(PlannerConfig config) : config_(config) {
  const PlannerConfig& c = config_;
  if (!(c.node_step_s > 0) || !(c.horizon_s >= c.node_step_s) ||
      !(c.search_horizon_s >= c.node_step_s))
    throw std::invalid_argument("planner: node_step_s and the horizons must be positive");
  if (!(c.descent_ramp_s > 0))
    throw std::invalid_argument("planner: descent_ramp_s must be positive");
  if (!(c.max_descent_speed_mps > 0) || !(c.descent_speed_mps > 0) ||
      c.descent_speed_mps > c.max_descent_speed_mps)
    throw std::invalid_argument(
        "planner: descent_speed_mps must lie in (0, max_descent_speed_mps]");
  if (!(c.follow_height_m >= 0) || !(c.search_altitude_m >= 0) || !(c.time_weight >= 0) ||
      !(c.clearance_m >= 0) || !(c.speed_max_mps > 0) || !(c.infeasible_cost >= 0))
    throw std::invalid_argument("planner: heights, weights and limits must not be negative");
}

std::vector<std::pair<double, KinematicState>> InterceptionPlanner::targets(
    const PlanRequest& r) const {
  const PlannerConfig& c = config_;
  std::vector<std::pair<double, KinematicState>> out;
  if (r.mode == PlannerMode::kSearch) {
    KinematicState hover;
    hover.position = {r.search_xy.x(), r.search_xy.y(), c.search_altitude_m};
    const int n = static_cast<int>(std::floor(c.search_horizon_s / c.node_step_s + 1e-9));
    for (int k = 1; k <= n; ++k) out.emplace_back(k * c.node_step_s, hover);
    return out;
  }
  const std::span<const PredictedPoint> p = r.platform;
  if (p.size() < 2)
    throw std::invalid_argument("planner: follow and final approach need a predicted trajectory");
  const double step = p[0].t;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (!(p[i].t > p[i - 1].t)) throw std::invalid_argument("planner: predicted times must ascend");
  if (!(step > 0)) throw std::invalid_argument("planner: predicted times must be after now");
  const std::size_t stride =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(c.node_step_s / step)));
  // Position of prediction index i (-1: now) in the horizontal plane.
  const auto xy = [&](std::ptrdiff_t i) -> Eigen::Vector2d {
    return i < 0 ? r.platform_position : p[static_cast<std::size_t>(i)].position.head<2>();
  };
  const double h0 = r.mav.position.z() - r.deck_z_m;
  // Central differences: every target has a predicted point after it (the last one is not one).
  for (std::size_t i = stride - 1; i + 1 < p.size() && p[i].t <= c.horizon_s + 1e-9; i += stride) {
    const auto k = static_cast<std::ptrdiff_t>(i);
    const double t = p[i].t;
    KinematicState s;
    const Eigen::Vector2d v = (xy(k + 1) - xy(k - 1)) / (2 * step);
    const Eigen::Vector2d acc = (xy(k + 1) - 2 * xy(k) + xy(k - 1)) / (step * step);
    s.velocity.head<2>() = v;
    s.acceleration.head<2>() = acc;
    s.position.head<2>() = xy(k);
    if (r.mode == PlannerMode::kFollow) {
      s.position.z() = r.deck_z_m + c.follow_height_m;
    } else {
      // From the MAV's vertical speed now towards -descent_speed_mps, exponentially.
      const double vd = c.descent_speed_mps, tau = c.descent_ramp_s;
      const double dv = std::clamp(r.mav.velocity.z(), -vd, 0.0) + vd, e = std::exp(-t / tau);
      s.position.z() = r.deck_z_m + h0 - vd * t + dv * tau * (1 - e);
      s.velocity.z() = -vd + dv * e;
      s.acceleration.z() = -dv / tau * e;
    }
    out.emplace_back(t, s);
  }
  if (out.empty())
    throw std::invalid_argument("planner: no predicted point within the horizon has a successor");
  return out;
}

Plan InterceptionPlanner::plan(const PlanRequest& r) const {
  if (!finite(r.mav) || !r.platform_position.allFinite() || !r.platform_velocity.allFinite())
    throw std::invalid_argument("planner: the MAV's and the platform's state must be finite");
  const PlannerConfig& c = config_;
  const auto nodes = targets(r);
  const std::size_t n = nodes.size();
  StateLimits limits;
  limits.speed_max_mps = c.speed_max_mps;
  limits.altitude_min_m = r.mode == PlannerMode::kFinalApproach
                              ? -std::numeric_limits<double>::infinity()
                              : std::min(r.deck_z_m + c.clearance_m, r.mav.position.z() - 0.05);
  if (r.mode == PlannerMode::kFinalApproach) limits.descent_max_mps = c.max_descent_speed_mps;

  // Dijkstra from node 0 over nodes 0..n (index k is target k - 1's node). The interception
  // edges are built when node 0 is settled, the ride-along edge of node k when k is.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n + 1, kInf);
  std::vector<std::int32_t> previous(n + 1, -1);
  std::vector<char> settled(n + 1, 0);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[0] = 0;
  open.emplace(0.0, 0);
  Plan plan;
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (settled[u]) continue;
    settled[u] = 1;
    if (u == n) break;
    const auto relax = [&](std::size_t v, double cost) {
      if (d + cost < dist[v]) {
        dist[v] = d + cost;
        previous[v] = static_cast<std::int32_t>(u);
        open.emplace(dist[v], v);
      }
    };
    if (u == 0) {
      for (std::size_t k = 1; k <= n; ++k) {
        const double t = nodes[k - 1].first;
        const MotionPrimitive m(r.mav, nodes[k - 1].second, t);
        ++plan.edges_evaluated;
        if (!m.feasible(c.input, limits)) continue;
        relax(k, m.cost() * t + c.time_weight * t);
      }
    } else {
      const double t = nodes[u].first - nodes[u - 1].first;
      const MotionPrimitive m(nodes[u - 1].second, nodes[u].second, t);
      ++plan.edges_evaluated;
      const bool ok = m.input_feasibility(c.input) == Feasibility::kFeasible;
      relax(u + 1, m.cost() * t + (ok ? 0.0 : c.infeasible_cost));
    }
  }

  std::size_t intercept = 0;
  if (dist[n] < kInf) {
    plan.feasible = true;
    plan.cost = dist[n];
    std::size_t k = n;
    while (previous[k] != 0) k = static_cast<std::size_t>(previous[k]);
    intercept = k;
  } else {
    intercept = n;  // the gentlest interception, flown although it failed a check
  }
  plan.intercept_s = nodes[intercept - 1].first;
  plan.segments.reserve(n - intercept + 1);
  plan.segments.emplace_back(r.mav, nodes[intercept - 1].second, plan.intercept_s);
  for (std::size_t k = intercept + 1; k <= n; ++k)
    plan.segments.emplace_back(nodes[k - 2].second, nodes[k - 1].second,
                               nodes[k - 1].first - nodes[k - 2].first);
  if (!plan.feasible) plan.cost = kInf;
  return plan;
}

}  // namespace aerie::landing
