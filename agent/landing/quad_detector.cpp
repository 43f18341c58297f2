#include "agent/landing/quad_detector.hpp"

#include <cmath>
#include <numbers>
#include <optional>

namespace aerie::landing {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Intersection of the lines through p + s u and q + t v (nullopt when parallel).
std::optional<Eigen::Vector2d> intersect(const Eigen::Vector2d& p, const Eigen::Vector2d& u,
                                         const Eigen::Vector2d& q, const Eigen::Vector2d& v) {
  const double d = cross2(u, v);
  if (std::abs(d) < 1e-9) return std::nullopt;
  return p + cross2(q - p, v) / d * u;
}

struct Link {
  int to;     // segment
  int entry;  // its end at the corner (0: a, 1: b)
  Eigen::Vector2d corner;
};

}  // namespace

Eigen::Vector2d Quad::centre() const {
  const auto x =
      intersect(corners[0], corners[2] - corners[0], corners[1], corners[3] - corners[1]);
  return x ? *x : (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
}

double Quad::heading() const {
  const Eigen::Vector2d d = corners[1] - corners[0];
  double h = std::atan2(d.y(), d.x());
  h = std::fmod(h, std::numbers::pi / 2);
  return h < 0 ? h + std::numbers::pi / 2 : h;
}

std::vector<Quad> find_quads(const std::vector<DeckSegment>& all, const DetectorConfig& c) {
  std::vector<DeckSegment> segs;
  for (const DeckSegment& s : all)
    if (s.length() >= c.quad_min_side_m) segs.push_back(s);
  const int n = static_cast<int>(segs.size());
  const double sin_min = std::sin(c.quad_min_corner_angle_deg * std::numbers::pi / 180);
  // links[2 * s + e]: the corners leaving segment s at its end e.
  std::vector<std::vector<Link>> links(static_cast<std::size_t>(2 * n));
  auto end = [&](int s, int e) -> const Eigen::Vector2d& { return e == 0 ? segs[s].a : segs[s].b; };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector2d u = segs[i].direction(), v = segs[j].direction();
      if (std::abs(cross2(u, v)) < sin_min) continue;
      const auto x = intersect(segs[i].a, u, segs[j].a, v);
      if (!x) continue;
      for (int ei = 0; ei < 2; ++ei) {
        if ((end(i, ei) - *x).norm() > c.quad_corner_gap_m) continue;
        for (int ej = 0; ej < 2; ++ej) {
          if ((end(j, ej) - *x).norm() > c.quad_corner_gap_m) continue;
          links[static_cast<std::size_t>(2 * i + ei)].push_back({j, ej, *x});
          links[static_cast<std::size_t>(2 * j + ej)].push_back({i, ei, *x});
        }
      }
    }
  std::vector<Quad> out;
  // s0 is the quad's smallest segment index; it leaves by its end e0 and the walk must return to
  // its other end. s1 < s3 keeps one of the two walking directions.
  for (int s0 = 0; s0 < n; ++s0)
    for (int e0 = 0; e0 < 2; ++e0)
      for (const Link& l1 : links[static_cast<std::size_t>(2 * s0 + e0)]) {
        if (l1.to <= s0) continue;
        for (const Link& l2 : links[static_cast<std::size_t>(2 * l1.to + 1 - l1.entry)]) {
          if (l2.to <= s0 || l2.to == l1.to) continue;
          for (const Link& l3 : links[static_cast<std::size_t>(2 * l2.to + 1 - l2.entry)]) {
            if (l3.to <= l1.to || l3.to == l2.to) continue;
            for (const Link& l4 : links[static_cast<std::size_t>(2 * l3.to + 1 - l3.entry)]) {
              if (l4.to != s0 || l4.entry != 1 - e0) continue;
              Quad q{{l1.corner, l2.corner, l3.corner, l4.corner}};
              // Convex, turning one way, no side shorter than a side may be.
              double sign = 0;
              bool ok = true;
              for (int k = 0; k < 4 && ok; ++k) {
                const Eigen::Vector2d e1 = q.corners[(k + 1) % 4] - q.corners[k];
                const Eigen::Vector2d e2 = q.corners[(k + 2) % 4] - q.corners[(k + 1) % 4];
                const double z = cross2(e1, e2);
                if (e1.norm() < c.quad_min_side_m || (sign != 0 && z * sign <= 0)) ok = false;
                sign = z;
              }
              if (ok) out.push_back(q);
            }
          }
        }
      }
  return out;
}

}  // namespace aerie::landing
