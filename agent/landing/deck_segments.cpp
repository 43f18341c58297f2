#include "agent/landing/deck_segments.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aerie::landing {

std::vector<DeckSegment> to_deck(const std::vector<ImageSegment>& segments, const DeckPlane& plane,
                                 double min_length_m) {
  std::vector<DeckSegment> out;
  out.reserve(segments.size());
  for (const ImageSegment& s : segments) {
    const auto a = plane.to_deck(s.a.x(), s.a.y());
    const auto b = plane.to_deck(s.b.x(), s.b.y());
    if (!a || !b) continue;
    DeckSegment d{*a, *b};
    if (d.length() >= min_length_m) out.push_back(d);
  }
  return out;
}

std::vector<DeckSegment> merge_collinear(std::vector<DeckSegment> segs, const DetectorConfig& c,
                                         double m_per_px) {
  std::sort(segs.begin(), segs.end(),
            [](const DeckSegment& x, const DeckSegment& y) { return x.length() > y.length(); });
  const double cos_tol = std::cos(c.merge_angle_deg * std::numbers::pi / 180);
  const double offset_tol = c.merge_offset_m + m_per_px;
  const double gap_tol = c.merge_gap_m + 2 * m_per_px;
  std::vector<bool> gone(segs.size(), false);
  std::vector<DeckSegment> out;
  out.reserve(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (gone[i]) continue;
    DeckSegment s = segs[i];
    const Eigen::Vector2d u = s.direction();
    const Eigen::Vector2d n(-u.y(), u.x());
    const Eigen::Vector2d origin = s.a;
    double lo = 0, hi = s.length();
    bool grew = true;
    while (grew) {
      grew = false;
      for (std::size_t j = i + 1; j < segs.size(); ++j) {
        if (gone[j]) continue;
        const DeckSegment& t = segs[j];
        if (std::abs(t.direction().dot(u)) < cos_tol) continue;
        if (std::abs(n.dot(t.a - origin)) > offset_tol ||
            std::abs(n.dot(t.b - origin)) > offset_tol)
          continue;
        double t0 = u.dot(t.a - origin), t1 = u.dot(t.b - origin);
        if (t0 > t1) std::swap(t0, t1);
        const double gap = std::max(t0 - hi, lo - t1);
        if (gap > gap_tol) continue;
        lo = std::min(lo, t0);
        hi = std::max(hi, t1);
        gone[j] = true;
        grew = true;
      }
    }
    out.push_back({origin + lo * u, origin + hi * u});
  }
  return out;
}

}  // namespace aerie::landing
