#include "coverage/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace aerie::coverage {
namespace {

// Parameter t in [0, 1] along ab of the points where ab meets segment cd (none, one, or the two
// ends of a collinear overlap). Returns false when they cross properly (a transversal crossing
// away from all four end points), which the caller treats as "leaves free space".
bool touch_params(const Point& a, const Point& b, const Point& c, const Point& d, double tol,
                  std::vector<double>& ts) {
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
    if ((da > tol && db < -tol) || (da < -tol && db > tol)) return false;  // proper crossing
  }
  // Touching: an end point of one lies on the other.
  if (std::abs(dc) <= tol && distance_to_segment(c, a, b) <= tol) ts.push_back(param(c));
  if (std::abs(dd) <= tol && distance_to_segment(d, a, b) <= tol) ts.push_back(param(d));
  if (std::abs(da) <= tol && distance_to_segment(a, c, d) <= tol) ts.push_back(0);
  if (std::abs(db) <= tol && distance_to_segment(b, c, d) <= tol) ts.push_back(1);
  return true;
}

}  // namespace

FreeSpace::FreeSpace(Ring boundary, std::vector<Ring> obstacles)
    : boundary_(std::move(boundary)), obstacles_(std::move(obstacles)) {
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
    if (strictly_inside(obstacles_[i], p, 1e-6)) return i;
  }
  return std::nullopt;
}

bool FreeSpace::contains(const Point& p, const Ignore& ignore, double tol) const {
  if (!in_ring(boundary_, p, tol)) return false;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (!ignore.contains(i) && strictly_inside(obstacles_[i], p, tol)) return false;
  }
  return true;
}

bool FreeSpace::segment_free(const Point& a, const Point& b, const Ignore& ignore,
                             double tol) const {
  if (!contains(a, ignore, tol) || !contains(b, ignore, tol)) return false;
  std::vector<double> ts{0.0, 1.0};
  auto scan = [&](const Ring& r) {
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      if (!touch_params(a, b, r[i], r[(i + 1) % n], tol, ts)) return false;
    }
    return true;
  };
  if (!scan(boundary_)) return false;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (!ignore.contains(i) && !scan(obstacles_[i])) return false;
  }
  // Between two consecutive touching points the segment is entirely on one side: test the middle.
  std::sort(ts.begin(), ts.end());
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (ts[i] - ts[i - 1] < 1e-12) continue;
    const Point m = a + (b - a) * ((ts[i] + ts[i - 1]) / 2);
    if (!contains(m, ignore, tol)) return false;
  }
  return true;
}

const FreeSpace::Graph& FreeSpace::graph(const Ignore& ignore) const {
  auto it = graphs_.find(ignore);
  if (it != graphs_.end()) return it->second;
  Graph g;
  g.adjacency.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    for (std::size_t j = i + 1; j < nodes_.size(); ++j) {
      if (segment_free(nodes_[i], nodes_[j], ignore)) {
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
  if (segment_free(a, b, ignore)) return {a, b};
  if (!contains(a, ignore) || !contains(b, ignore)) return {};
  const Graph& g = graph(ignore);
  const std::size_t n = nodes_.size();
  const std::size_t src = n, dst = n + 1;
  std::vector<double> dist(n + 2, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> prev(n + 2, SIZE_MAX);
  std::vector<char> a_sees(n), b_sees(n);
  for (std::size_t i = 0; i < n; ++i) {
    a_sees[i] = segment_free(a, nodes_[i], ignore);
    b_sees[i] = segment_free(nodes_[i], b, ignore);
  }
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[src] = 0;
  queue.emplace(0, src);
  auto point = [&](std::size_t i) { return i == src ? a : i == dst ? b : nodes_[i]; };
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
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
      for (const auto& [v, w] : g.adjacency[u]) relax(v, w);
      if (b_sees[u]) relax(dst, (nodes_[u] - b).norm());
    }
  }
  if (prev[dst] == SIZE_MAX) return {};
  std::vector<Point> path;
  for (std::size_t v = dst; v != SIZE_MAX; v = prev[v]) path.push_back(point(v));
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace aerie::coverage
