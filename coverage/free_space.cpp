#include "coverage/free_space.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <queue>

namespace aerie::coverage {
namespace {

// Parameter t in [0, 1] along ab of the points where ab meets segment cd (none, one, or the two
// ends of a collinear overlap). Returns false when they cross properly (a transversal crossing
// away from all four end points), which the caller treats as "leaves free space".
bool touch_params(const Point& a, const Point& b, const Point& c, const Point& d, double tol,
                  std::vector<double>& ts, double* cross_at = nullptr) {
  const Point ab = b - a;
  const double len = ab.norm();
  if (len == 0) return true;
  const double dc = cross(a, b, c) / len;  // signed distances of c, d from line ab
  const double dd = cross(a, b, d) / len;
  const Point cd = d - c;
  const double cdlen = cd.norm();
  if (cdlen == 0) return true;
  const double da = cross(c, d, a) / cdlen;
  const double db = cross(c, d, b) / cdlen;
  auto param = [&](const Point& p) { return std::clamp((p - a).dot(ab) / (len * len), 0.0, 1.0); };
  if (std::abs(dc) <= tol && std::abs(dd) <= tol) {  // collinear
    for (const Point& p : {c, d}) {
      const double t = (p - a).dot(ab) / (len * len);
      if (t >= 0 && t <= 1) ts.push_back(t);
    }
    return true;
  }
  if ((dc > tol && dd < -tol) || (dc < -tol && dd > tol)) {
    if ((da > tol && db < -tol) || (da < -tol && db > tol)) {  // proper crossing
      if (cross_at != nullptr) *cross_at = std::min(*cross_at, da / (da - db));
      return false;
    }
  }
  // Touching: an end point of one lies on the other.
  if (std::abs(dc) <= tol && distance_to_segment(c, a, b) <= tol) ts.push_back(param(c));
  if (std::abs(dd) <= tol && distance_to_segment(d, a, b) <= tol) ts.push_back(param(d));
  if (std::abs(da) <= tol && distance_to_segment(a, c, d) <= tol) ts.push_back(0);
  if (std::abs(db) <= tol && distance_to_segment(b, c, d) <= tol) ts.push_back(1);
  return true;
}

std::vector<Box> edge_boxes(const Ring& r) {
  std::vector<Box> out;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) out.push_back(box_of({r[i], r[(i + 1) % n]}));
  return out;
}

}  // namespace

FreeSpace::FreeSpace(Ring boundary, std::vector<Ring> obstacles)
    : boundary_(std::move(boundary)), obstacles_(std::move(obstacles)) {
  for (const Ring& o : obstacles_) boxes_.push_back(box_of(o));
  boundary_edge_boxes_ = edge_boxes(boundary_);
  for (const Ring& o : obstacles_) obstacle_edge_boxes_.push_back(edge_boxes(o));
  for (const Point& p : boundary_) nodes_.push_back(p);
  for (const Ring& o : obstacles_) {
    for (const Point& p : o) {
      if (in_ring(boundary_, p)) nodes_.push_back(p);
    }
  }
}

bool FreeSpace::strictly_inside(const Ring& ring, const Point& p, double tol) const {
  if (!in_ring(ring, p, 0)) return false;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    if (distance_to_segment(p, ring[i], ring[(i + 1) % n]) <= tol) return false;
  }
  return true;
}

std::optional<std::size_t> FreeSpace::obstacle_at(const Point& p) const {
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (boxes_[i].near(p, 0) && strictly_inside(obstacles_[i], p, 1e-6)) return i;
  }
  return std::nullopt;
}

bool FreeSpace::contains(const Point& p, const Ignore& ignore, double tol) const {
  if (!in_ring(boundary_, p, tol)) return false;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (boxes_[i].near(p, 0) && !ignore.contains(i) && strictly_inside(obstacles_[i], p, tol)) {
      return false;
    }
  }
  return true;
}

bool FreeSpace::meeting_params(const Point& a, const Point& b, const Ignore& ignore, double tol,
                               std::vector<double>& ts, double* cross) const {
  bool ok = true;
  auto scan = [&](const Ring& r, const std::vector<Box>& edge_boxes) {
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      if (!edge_boxes[i].meets(a, b, 2 * tol)) continue;  // margin for rounding
      if (!touch_params(a, b, r[i], r[(i + 1) % n], tol, ts, cross)) {
        ok = false;
        if (cross == nullptr) return;
      }
    }
  };
  scan(boundary_, boundary_edge_boxes_);
  for (std::size_t i = 0; i < obstacles_.size() && (ok || cross != nullptr); ++i) {
    if (boxes_[i].meets(a, b, tol) && !ignore.contains(i))
      scan(obstacles_[i], obstacle_edge_boxes_[i]);
  }
  return ok;
}

bool FreeSpace::segment_free(const Point& a, const Point& b, const Ignore& ignore,
                             double tol) const {
  if (!contains(a, ignore, tol) || !contains(b, ignore, tol)) return false;
  return between_free(a, b, ignore, tol);
}

bool FreeSpace::between_free(const Point& a, const Point& b, const Ignore& ignore,
                             double tol) const {
  std::vector<double> ts{0.0, 1.0};
  if (!meeting_params(a, b, ignore, tol, ts, nullptr)) return false;
  // Between two consecutive meeting points the segment is entirely on one side: test the middle.
  std::sort(ts.begin(), ts.end());
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (ts[i] - ts[i - 1] < 1e-12) continue;
    const Point m = a + (b - a) * ((ts[i] + ts[i - 1]) / 2);
    if (!contains(m, ignore, tol)) return false;
  }
  return true;
}

double FreeSpace::free_fraction(const Point& a, const Point& b, const Ignore& ignore,
                                double tol) const {
  if (!contains(a, ignore, tol)) return 0;
  double cross = 1;
  std::vector<double> ts{0.0, 1.0};
  meeting_params(a, b, ignore, tol, ts, &cross);
  ts.push_back(cross);
  std::sort(ts.begin(), ts.end());
  double reach = 0;
  for (std::size_t i = 1; i < ts.size() && ts[i] <= cross; ++i) {
    if (ts[i] - ts[i - 1] < 1e-12) continue;
    const Point m = a + (b - a) * ((ts[i] + ts[i - 1]) / 2);
    if (!contains(m, ignore, tol)) break;
    reach = ts[i];
  }
  return reach;
}

const FreeSpace::Graph& FreeSpace::graph(const Ignore& ignore) const {
  auto it = graphs_.find(ignore);
  if (it != graphs_.end()) return it->second;
  Graph g;
  g.adjacency.resize(nodes_.size());
  for (const Point& p : nodes_) g.free.push_back(contains(p, ignore) ? 1 : 0);
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    for (std::size_t j = i + 1; j < nodes_.size(); ++j) {
      if (g.free[i] && g.free[j] && between_free(nodes_[i], nodes_[j], ignore, 1e-6)) {
        const double d = (nodes_[i] - nodes_[j]).norm();
        g.adjacency[i].emplace_back(j, d);
        g.adjacency[j].emplace_back(i, d);
      }
    }
  }
  return graphs_.emplace(ignore, std::move(g)).first->second;
}

std::vector<Point> FreeSpace::shortest_path(const Point& a, const Point& b,
                                            const Ignore& ignore) const {
  PathKey key{{std::bit_cast<std::uint64_t>(a.x()), std::bit_cast<std::uint64_t>(a.y()),
               std::bit_cast<std::uint64_t>(b.x()), std::bit_cast<std::uint64_t>(b.y())},
              ignore};
  auto it = paths_.find(key);
  if (it == paths_.end()) it = paths_.emplace(std::move(key), search_path(a, b, ignore)).first;
  return it->second;
}

std::vector<Point> FreeSpace::search_path(const Point& a, const Point& b,
                                          const Ignore& ignore) const {
  if (segment_free(a, b, ignore)) return {a, b};
  if (!contains(a, ignore) || !contains(b, ignore)) return {};
  const Graph& g = graph(ignore);
  const std::size_t n = nodes_.size();
  // Detours rarely go far from the straight line: search the corners near it first, then all.
  const double margin = 0.5 * (b - a).norm() + 10;
  const Box near{std::min(a.x(), b.x()) - margin, std::min(a.y(), b.y()) - margin,
                 std::max(a.x(), b.x()) + margin, std::max(a.y(), b.y()) + margin};
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<char> use(n, 1);
    if (pass == 0) {
      for (std::size_t i = 0; i < n; ++i) use[i] = near.near(nodes_[i], 0);
    }
    const std::size_t src = n, dst = n + 1;
    std::vector<double> dist(n + 2, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> prev(n + 2, SIZE_MAX);
    std::vector<char> a_sees(n, 0), b_sees(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!use[i]) continue;
      // a and b are in free space (checked above), node i as the graph holds.
      a_sees[i] = g.free[i] && between_free(a, nodes_[i], ignore, 1e-6);
      b_sees[i] = g.free[i] && between_free(nodes_[i], b, ignore, 1e-6);
    }
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[src] = 0;
    queue.emplace(0, src);
    auto point = [&](std::size_t i) { return i == src ? a : i == dst ? b : nodes_[i]; };
    while (!queue.empty()) {
      // Not a structured binding: clang before 16 does not let the lambda below capture one.
      const double d = queue.top().first;
      const std::size_t u = queue.top().second;
      queue.pop();
      if (d > dist[u]) continue;
      if (u == dst) break;
      auto relax = [&](std::size_t v, double w) {
        if (dist[u] + w < dist[v]) {
          dist[v] = dist[u] + w;
          prev[v] = u;
          queue.emplace(dist[v], v);
        }
      };
      if (u == src) {
        for (std::size_t i = 0; i < n; ++i) {
          if (a_sees[i]) relax(i, (a - nodes_[i]).norm());
        }
      } else {
        for (const auto& [v, w] : g.adjacency[u]) {
          if (use[v]) relax(v, w);
        }
        if (b_sees[u]) relax(dst, (nodes_[u] - b).norm());
      }
    }
    if (prev[dst] == SIZE_MAX) continue;
    std::vector<Point> path;
    for (std::size_t v = dst; v != SIZE_MAX; v = prev[v]) path.push_back(point(v));
    std::reverse(path.begin(), path.end());
    return path;
  }
  return {};
}

}  // namespace aerie::coverage
