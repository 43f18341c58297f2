#include "agent/landing/cross_detector.hpp"

#include <cmath>
#include <numbers>

namespace aerie::landing {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Two segments on one line, pointing at each other across a gap.
struct Cluster {
  Eigen::Vector2d u;         // unit direction from the first arm to the second
  Eigen::Vector2d inner[2];  // inner ends of the first and the second arm
  Eigen::Vector2d mid[2];    // midpoints of the arms
  Eigen::Vector2d point;     // a point of the averaged line (the gap's middle)
  double length = 0;         // both arms together
};

double line_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& u) {
  return std::abs(u.x() * (p.y() - q.y()) - u.y() * (p.x() - q.x()));
}

}  // namespace

std::vector<CrossCandidate> find_crosses(const std::vector<DeckSegment>& all,
                                         const DetectorConfig& c, double m_per_px) {
  std::vector<DeckSegment> segs;
  for (const DeckSegment& s : all)
    if (s.length() >= c.cross_min_segment_m) segs.push_back(s);
  const double cos_line = std::cos(c.cross_line_angle_deg * kDeg);
  const double cos_par = std::cos(c.cross_parallel_angle_deg * kDeg);
  const double offset_tol = c.cross_line_offset_m + m_per_px;

  std::vector<Cluster> clusters;
  for (std::size_t i = 0; i < segs.size(); ++i)
    for (std::size_t j = i + 1; j < segs.size(); ++j) {
      const Eigen::Vector2d ui = segs[i].direction();
      if (std::abs(ui.dot(segs[j].direction())) < cos_line) continue;
      if (line_distance(segs[j].a, segs[i].a, ui) > offset_tol ||
          line_distance(segs[j].b, segs[i].a, ui) > offset_tol)
        continue;
      // Along ui from i's first end: i covers [0, li], j covers [t0, t1].
      const double li = segs[i].length();
      double t0 = ui.dot(segs[j].a - segs[i].a), t1 = ui.dot(segs[j].b - segs[i].a);
      Eigen::Vector2d j_lo = segs[j].a, j_hi = segs[j].b;
      if (t0 > t1) {
        std::swap(t0, t1);
        std::swap(j_lo, j_hi);
      }
      Cluster k;
      if (t0 >= li) {  // i, gap, j
        k.u = ui;
        k.inner[0] = segs[i].b;
        k.inner[1] = j_lo;
        k.mid[0] = (segs[i].a + segs[i].b) / 2;
        k.mid[1] = (segs[j].a + segs[j].b) / 2;
      } else if (t1 <= 0) {  // j, gap, i
        k.u = ui;
        k.inner[0] = j_hi;
        k.inner[1] = segs[i].a;
        k.mid[0] = (segs[j].a + segs[j].b) / 2;
        k.mid[1] = (segs[i].a + segs[i].b) / 2;
      } else {
        continue;  // overlapping: not two arms of one edge
      }
      const double gap = k.u.dot(k.inner[1] - k.inner[0]);
      if (gap < c.cross_gap_min_m || gap > c.cross_gap_max_m) continue;
      k.point = (k.inner[0] + k.inner[1]) / 2;
      k.length = li + segs[j].length();
      clusters.push_back(k);
    }

  std::vector<CrossCandidate> out;
  for (std::size_t a = 0; a < clusters.size(); ++a)
    for (std::size_t b = a + 1; b < clusters.size(); ++b) {
      const Cluster& p = clusters[a];
      Cluster q = clusters[b];
      const double d = p.u.dot(q.u);
      if (std::abs(d) < cos_par) continue;
      if (d < 0) {  // walk q the same way as p
        q.u = -q.u;
        std::swap(q.inner[0], q.inner[1]);
        std::swap(q.mid[0], q.mid[1]);
      }
      const double w = line_distance(q.point, p.point, p.u);
      if (w < c.cross_width_min_m || w > c.cross_width_max_m) continue;
      // The two gaps face each other across the bar.
      if (std::abs(p.u.dot(q.point - p.point)) > c.cross_width_max_m) continue;
      CrossCandidate x;
      x.centre = (p.inner[0] + p.inner[1] + q.inner[0] + q.inner[1]) / 4;
      const Eigen::Vector2d along = p.length >= q.length ? p.u : q.u;
      x.heading = std::atan2(along.y(), along.x());
      if (x.heading < 0) x.heading += std::numbers::pi;
      x.w1 = (line_distance(p.mid[0], q.point, q.u) + line_distance(q.mid[0], p.point, p.u)) / 2;
      x.w2 = (line_distance(p.mid[1], q.point, q.u) + line_distance(q.mid[1], p.point, p.u)) / 2;
      x.c1 = (p.inner[0] - q.inner[1]).norm();
      x.c2 = (p.inner[1] - q.inner[0]).norm();
      out.push_back(x);
    }
  return out;
}

}  // namespace aerie::landing
