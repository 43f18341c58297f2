#include "coverage/free_area.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <cmath>

namespace aerie::coverage {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWH = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

// A checked exact polygon, counter-clockwise, from a ring; consecutive duplicates dropped.
Polygon exact(const Ring& ring, const std::string& what) {
  Polygon p;
  for (const Point& q : ring) {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y()))
      throw PlanError(what + ": a vertex is not finite");
    const K::Point_2 e(q.x(), q.y());
    if (p.is_empty() || (e != *(p.vertices_end() - 1))) p.push_back(e);
  }
  if (p.size() > 1 && p[0] == p[p.size() - 1]) p.erase(p.vertices_end() - 1);
  if (p.size() < 3) {
    throw PlanError(what + ": fewer than 3 distinct vertices (" + std::to_string(p.size()) + ")");
  }
  if (!p.is_simple()) throw PlanError(what + ": the ring intersects itself");
  if (p.orientation() == CGAL::COLLINEAR) throw PlanError(what + ": the ring encloses no area");
  if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
  return p;
}

Ring to_ring(const Polygon& p) {
  Ring r;
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it) {
    r.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  }
  return r;
}

FreeArea from_set(const PolygonSet& set, double min_area) {
  std::vector<PolygonWH> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  FreeArea out;
  for (const PolygonWH& pwh : parts) {
    K::FT a = pwh.outer_boundary().area();
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) a += h->area();  // holes are cw
    const double ad = CGAL::to_double(a);
    if (ad < min_area) continue;
    PolygonWithHoles c;
    c.outer = to_ring(pwh.outer_boundary());
    orient(c.outer, true);
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) {
      c.holes.push_back(to_ring(*h));
      orient(c.holes.back(), false);
    }
    out.components.push_back(std::move(c));
    out.area_m2 += ad;
  }
  return out;
}

PolygonSet to_set(const FreeArea& area) {
  PolygonSet set;
  for (const PolygonWithHoles& c : area.components) {
    PolygonSet piece(exact(c.outer, "free area"));
    for (const Ring& h : c.holes) piece.difference(exact(h, "free area hole"));
    set.join(piece);
  }
  return set;
}

}  // namespace

FreeArea compute_free_area(const Arena& arena, std::vector<std::string>* warnings) {
  const Polygon outer = exact(arena.boundary.outer, "arena outer ring");
  PolygonSet set(outer);
  for (std::size_t i = 0; i < arena.boundary.holes.size(); ++i) {
    set.difference(exact(arena.boundary.holes[i], "arena hole " + std::to_string(i + 1)));
  }
  for (const Keepout& k : arena.keepouts) {
    const Polygon p = exact(k.ring, "keep-out '" + k.name + "'");
    if (!CGAL::do_intersect(outer, p)) {
      if (warnings != nullptr)
        warnings->push_back("keep-out '" + k.name + "' lies outside the arena");
      continue;
    }
    set.difference(p);
  }
  FreeArea out = from_set(set, 1e-6);
  if (out.components.empty()) throw PlanError("the keep-outs and holes cover the whole arena");
  return out;
}

FreeArea subtract(const FreeArea& area, const std::vector<Ring>& removed, double min_area_m2) {
  PolygonSet set = to_set(area);
  PolygonSet cut;
  for (const Ring& r : removed) {
    if (r.size() >= 3 && std::abs(signed_area(r)) > 1e-12) cut.join(exact(r, "removed area"));
  }
  set.difference(cut);
  return from_set(set, min_area_m2);
}

}  // namespace aerie::coverage
