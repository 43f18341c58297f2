#include "coverage/coverage_check.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>

namespace aerie::coverage {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWH = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

Polygon exact(const Ring& r) {
  Polygon p;
  for (const Point& q : r) p.push_back(K::Point_2(q.x(), q.y()));
  if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
  return p;
}

K::FT area_of(const PolygonSet& set) {
  std::vector<PolygonWH> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  K::FT a = 0;
  for (const PolygonWH& p : parts) {
    a += p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += h->area();
  }
  return a;
}

}  // namespace

Ring swath_polygon(const Swath& s) {
  const Point d = s.b - s.a;
  const double len = d.norm();
  const Point u = len > 0 ? Point(d / len) : Point(1, 0);
  const Point n(-u.y() * s.width / 2, u.x() * s.width / 2);
  const Point e = u * (s.length / 2);
  return {s.a - e - n, s.b + e - n, s.b + e + n, s.a - e + n};
}

double coverage_ratio(const FreeArea& area, const std::vector<Swath>& swaths) {
  PolygonSet target;
  for (const PolygonWithHoles& c : area.components) {
    PolygonSet piece(exact(c.outer));
    for (const Ring& h : c.holes) piece.difference(exact(h));
    target.join(piece);
  }
  const K::FT total = area_of(target);
  if (total <= 0) return 1.0;
  std::vector<Polygon> rects;
  for (const Swath& s : swaths) {
    if ((s.b - s.a).norm() < 1e-9 || s.width <= 0) continue;
    rects.push_back(exact(swath_polygon(s)));
  }
  PolygonSet covered;
  covered.join(rects.begin(), rects.end());
  covered.intersection(target);
  return CGAL::to_double(area_of(covered) / total);
}

}  // namespace aerie::coverage
