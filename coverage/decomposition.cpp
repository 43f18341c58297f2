#include "coverage/decomposition.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/Polygon_vertical_decomposition_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <optional>
#include <stdexcept>
#include <tuple>

namespace aerie::coverage {
namespace {

using Ik = CGAL::Exact_predicates_inexact_constructions_kernel;
using PartitionTraits = CGAL::Partition_traits_2<Ik>;
using Ek = CGAL::Exact_predicates_exact_constructions_kernel;

double abs_area(const Ring& r) { return std::abs(signed_area(r)); }

Ring clean(Ring r) {
  orient(r, true);
  return remove_collinear(r, 1e-9);
}

// Greene's optimal partition (no holes). Collinear vertices are removed first: they break it.
std::vector<Ring> optimal_partition(const Ring& outer, bool approximate) {
  PartitionTraits::Polygon_2 poly;
  for (const Point& p : clean(outer)) poly.push_back(PartitionTraits::Point_2(p.x(), p.y()));
  std::list<PartitionTraits::Polygon_2> parts;
  if (approximate) {
    CGAL::approx_convex_partition_2(poly.vertices_begin(), poly.vertices_end(),
                                    std::back_inserter(parts), PartitionTraits());
  } else {
    CGAL::optimal_convex_partition_2(poly.vertices_begin(), poly.vertices_end(),
                                     std::back_inserter(parts), PartitionTraits());
  }
  std::vector<Ring> out;
  for (const auto& part : parts) {
    Ring r;
    for (auto it = part.vertices_begin(); it != part.vertices_end(); ++it)
      r.emplace_back(it->x(), it->y());
    out.push_back(clean(std::move(r)));
  }
  return out;
}

Point rotate(const Point& p, double c, double s) {
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

// Vertical decomposition after rotating by `angle`, so the cuts run at angle + 90 degrees in the
// original frame; quarter turns are applied exactly.
std::vector<Ring> vertical_decomposition(const PolygonWithHoles& region, double angle) {
  double c = std::cos(angle), s = std::sin(angle);
  const double quarter = angle / (M_PI / 2);
  if (std::abs(quarter - std::round(quarter)) < 1e-12) {
    const int q = ((static_cast<int>(std::lround(quarter)) % 4) + 4) % 4;
    const double cs[4] = {1, 0, -1, 0};
    c = cs[q];
    s = cs[(q + 3) % 4];
  }
  auto exact = [&](const Ring& ring, bool ccw) {
    CGAL::Polygon_2<Ek> p;
    for (const Point& q : ring) {
      const Point r = rotate(q, c, s);
      p.push_back(Ek::Point_2(r.x(), r.y()));
    }
    if ((p.orientation() == CGAL::COUNTERCLOCKWISE) != ccw) p.reverse_orientation();
    return p;
  };
  CGAL::Polygon_with_holes_2<Ek> pwh(exact(region.outer, true));
  for (const Ring& h : region.holes) pwh.add_hole(exact(h, false));
  std::list<CGAL::Polygon_2<Ek>> parts;
  CGAL::Polygon_vertical_decomposition_2<Ek> decomp;
  decomp(pwh, std::back_inserter(parts));
  std::vector<Ring> out;
  for (const auto& part : parts) {
    Ring r;
    for (auto it = part.vertices_begin(); it != part.vertices_end(); ++it) {
      r.push_back(rotate(Point(CGAL::to_double(it->x()), CGAL::to_double(it->y())), c, -s));
    }
    r = clean(std::move(r));
    if (r.size() >= 3 && abs_area(r) > 1e-9) out.push_back(std::move(r));
  }
  return out;
}

// The union of two pieces as one ring, when it is one polygon without holes (exact Boolean union,
// so the area is kept).
std::optional<Ring> exact_union(const Ring& a, const Ring& b) {
  auto exact = [](const Ring& r) {
    CGAL::Polygon_2<Ek> p;
    for (const Point& q : r) p.push_back(Ek::Point_2(q.x(), q.y()));
    if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
    return p;
  };
  CGAL::Polygon_with_holes_2<Ek> u;
  if (!CGAL::join(exact(a), exact(b), u) || u.has_holes()) return std::nullopt;
  Ring r;
  for (auto it = u.outer_boundary().vertices_begin(); it != u.outer_boundary().vertices_end();
       ++it) {
    r.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  }
  return clean(std::move(r));
}

}  // namespace

std::vector<Ring> merge_convex(
    std::vector<Ring> pieces,
    const std::function<bool(const Ring&, const Ring&, const Ring&)>& accept) {
  // Alive pieces and, for each touching pair whose convex hull is (nearly) their union, a
  // candidate; a merge replaces two pieces by one and adds that one's candidates.
  std::vector<char> alive(pieces.size(), 1);
  std::vector<Box> boxes;
  for (const Ring& r : pieces) boxes.push_back(box_of(r));
  using Candidate = std::tuple<double, std::size_t, std::size_t>;
  std::vector<Candidate> heap;
  auto consider = [&](std::size_t i, std::size_t j) {
    if (!boxes[i].touches(boxes[j], 1e-6)) return;
    std::vector<Point> pts(pieces[i]);
    pts.insert(pts.end(), pieces[j].begin(), pieces[j].end());
    const Ring hull = convex_hull(std::move(pts));
    const double sum = abs_area(pieces[i]) + abs_area(pieces[j]);
    if (hull.size() >= 3 && abs_area(hull) - sum <= 1e-6 * sum) {
      heap.emplace_back(sum, std::min(i, j), std::max(i, j));
      std::push_heap(heap.begin(), heap.end());
    }
  };
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pieces.size(); ++j) consider(i, j);
  }
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const auto [sum, i, j] = heap.back();
    heap.pop_back();
    if (!alive[i] || !alive[j]) continue;
    std::optional<Ring> u = exact_union(pieces[i], pieces[j]);
    if (!u || !is_convex(*u, kConvexTolerance) || !accept(pieces[i], pieces[j], *u)) continue;
    alive[i] = alive[j] = 0;
    pieces.push_back(std::move(*u));
    boxes.push_back(box_of(pieces.back()));
    alive.push_back(1);
    const std::size_t k = pieces.size() - 1;
    for (std::size_t m = 0; m < k; ++m) {
      if (alive[m]) consider(m, k);
    }
  }
  std::vector<Ring> out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (alive[i]) out.push_back(std::move(pieces[i]));
  }
  return out;
}

std::string validate_decomposition(const PolygonWithHoles& region,
                                   const std::vector<Ring>& pieces) {
  if (pieces.empty()) return "no pieces";
  double sum = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Ring& p = pieces[i];
    if (p.size() < 3) return "piece " + std::to_string(i) + " has fewer than 3 vertices";
    if (!is_convex(p, kConvexTolerance)) return "piece " + std::to_string(i) + " is not convex";
    sum += abs_area(p);
    for (const Point& q : p) {
      bool inside = in_ring(region.outer, q, 1e-6);
      for (const Ring& h : region.holes) {
        if (!inside) break;
        if (!in_ring(h, q, 0)) continue;
        double to_edge = INFINITY;
        for (std::size_t k = 0; k < h.size(); ++k) {
          to_edge = std::min(to_edge, distance_to_segment(q, h[k], h[(k + 1) % h.size()]));
        }
        inside = to_edge <= 1e-6;
      }
      if (!inside) return "piece " + std::to_string(i) + " has a vertex outside the region";
    }
  }
  const double total = area(region);
  if (std::abs(sum - total) > 1e-9 * total) {
    return "piece areas sum to " + std::to_string(sum) + " m^2, the region has " +
           std::to_string(total) + " m^2";
  }
  std::vector<Box> boxes;
  for (const Ring& r : pieces) boxes.push_back(box_of(r));
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pieces.size(); ++j) {
      if (boxes[i].touches(boxes[j], 0) &&
          !convex_interiors_disjoint(pieces[i], pieces[j], kConvexTolerance)) {
        return "pieces " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
      }
    }
  }
  return "";
}

Decomposition convex_decomposition(const PolygonWithHoles& region, const DecompositionCost& cost) {
  struct Candidate {
    std::string method;
    std::function<std::vector<Ring>()> make;
  };
  std::vector<Candidate> candidates;
  if (region.holes.empty()) {
    const Ring outer = clean(region.outer);
    if (is_convex(outer, kConvexTolerance)) {
      candidates.push_back({"convex", [outer] { return std::vector<Ring>{outer}; }});
    }
    candidates.push_back(
        {"optimal partition", [&] { return optimal_partition(region.outer, false); }});
    candidates.push_back(
        {"approximate partition", [&] { return optimal_partition(region.outer, true); }});
  }
  // Vertical decompositions whose cuts run along each edge direction of the region.
  std::vector<double> angles;
  auto add_angle = [&](double a) {
    a = std::fmod(a + 2 * M_PI, M_PI);
    for (double b : angles) {
      if (std::abs(a - b) < 1e-5 || std::abs(std::abs(a - b) - M_PI) < 1e-5) return;
    }
    angles.push_back(a);
  };
  add_angle(0);
  add_angle(M_PI / 2);
  // Then the directions of the longest edges, longest first.
  std::vector<std::pair<double, double>> edges;  // (length, angle)
  auto edges_of = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Point e = r[(i + 1) % r.size()] - r[i];
      if (e.norm() > 1e-6) edges.emplace_back(e.norm(), std::atan2(e.y(), e.x()));
    }
  };
  edges_of(region.outer);
  for (const Ring& h : region.holes) edges_of(h);
  std::sort(edges.begin(), edges.end(), std::greater<>());
  for (const auto& [len, angle] : edges) {
    if (angles.size() >= 8) break;
    add_angle(angle);
  }
  for (double cut : angles) {
    // Rotating by (pi/2 - cut) makes the cut direction vertical.
    candidates.push_back(
        {"vertical decomposition, cuts at " +
             std::to_string(static_cast<int>(std::lround(cut * 180 / M_PI))) + " deg",
         [&region, cut] { return vertical_decomposition(region, M_PI / 2 - cut); }});
  }

  Decomposition best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Candidate& c : candidates) {
    std::vector<Ring> pieces;
    try {
      pieces = c.make();
    } catch (const std::exception& e) {
      best.rejected.push_back(c.method + ": " + e.what());
      continue;
    }
    pieces =
        merge_convex(std::move(pieces), [](const Ring&, const Ring&, const Ring&) { return true; });
    const std::string why = validate_decomposition(region, pieces);
    if (!why.empty()) {
      best.rejected.push_back(c.method + ": " + why);
      continue;
    }
    const double k = cost(pieces);
    if (k < best_cost) {
      best_cost = k;
      best.pieces = std::move(pieces);
      best.method = c.method;
    }
  }
  if (best.pieces.empty()) {
    std::string all;
    for (const auto& r : best.rejected) all += "; " + r;
    throw std::runtime_error("no valid convex decomposition" + all);
  }
  return best;
}

}  // namespace aerie::coverage
