#include "console/map_view.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "console/palette.hpp"

namespace aerie::console {

MapTransform::MapTransform(Eigen::Vector2d world_min, Eigen::Vector2d world_max,
                           Eigen::Vector2d pixel_min, Eigen::Vector2d pixel_max, double margin) {
  const Eigen::Vector2d extent = (world_max - world_min).cwiseMax(Eigen::Vector2d(1, 1));
  const Eigen::Vector2d room = (pixel_max - pixel_min - Eigen::Vector2d(2 * margin, 2 * margin))
                                   .cwiseMax(Eigen::Vector2d(1, 1));
  scale_ = std::min(room.x() / extent.x(), room.y() / extent.y());
  world_centre_ = 0.5 * (world_min + world_max);
  pixel_centre_ = 0.5 * (pixel_min + pixel_max);
}

Eigen::Vector2d MapTransform::to_pixel(const Eigen::Vector2d& enu) const {
  const Eigen::Vector2d d = (enu - world_centre_) * scale_;
  return {pixel_centre_.x() + d.x(), pixel_centre_.y() - d.y()};
}

Eigen::Vector2d MapTransform::to_enu(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d = pixel - pixel_centre_;
  return {world_centre_.x() + d.x() / scale_, world_centre_.y() - d.y() / scale_};
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> map_extent(const ConsoleModel& model,
                                                                      const FleetSnapshot& fleet,
                                                                      const SetupOverlay* setup) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-INFINITY);
  auto take = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  if (setup != nullptr && !setup->arena.view.boundary.empty()) {
    for (const auto& p : setup->arena.view.boundary) take(p);
  } else if (model.arena() && !model.arena()->boundary.empty()) {
    for (const auto& p : model.arena()->boundary) take(p);
  } else {
    for (const auto& [id, m] : model.missions())
      for (const auto& p : m.path) take(p);
    for (const auto& [id, t] : model.trails())
      for (const auto& p : t) take(p);
    for (const MavView& m : fleet.mavs)
      if (m.has_odometry) take(m.position.head<2>());
  }
  if (!(lo.x() <= hi.x())) return std::nullopt;
  return std::make_pair(lo, hi);
}

namespace {

const std::map<int, MissionView> kNoMissions;

ImVec2 im(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

void polyline(ImDrawList* dl, const MapTransform& t, const Ring& ring, ImU32 colour, bool closed,
              float thickness) {
  if (ring.size() < 2) return;
  std::vector<ImVec2> pts;
  pts.reserve(ring.size());
  for (const auto& p : ring) pts.push_back(im(t.to_pixel(p)));
  dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), colour,
                  closed ? ImDrawFlags_Closed : ImDrawFlags_None, thickness);
}

Rgba object_colour(std::int8_t colour) {
  using C = aerie_msgs::object_color_t;
  switch (colour) {
    case C::RED:
      return {230, 40, 40, 255};
    case C::GREEN:
      return {40, 200, 60, 255};
    case C::BLUE:
      return {50, 90, 240, 255};
    case C::YELLOW:
      return {240, 230, 40, 255};
    case C::ORANGE:
      return {250, 150, 30, 255};
    default:
      return {200, 200, 200, 255};
  }
}

void draw_arena(ImDrawList* dl, const MapTransform& t, const ArenaView& a, bool with_zone) {
  polyline(dl, t, a.boundary, IM_COL32(220, 220, 220, 255), true, 2);
  for (const auto& h : a.holes) polyline(dl, t, h, IM_COL32(160, 160, 160, 255), true, 1);
  for (const auto& k : a.keepouts) polyline(dl, t, k, packed(kFaultColour), true, 2);
  if (with_zone) polyline(dl, t, a.dropping_zone, IM_COL32(250, 150, 30, 255), true, 1);
  const ImVec2 box = im(t.to_pixel(a.dropbox));
  dl->AddRect({box.x - 5, box.y - 5}, {box.x + 5, box.y + 5}, IM_COL32(255, 255, 255, 255), 0, 0,
              2);
}

// The set-up's arena, its plan preview and its corners; returns the corners drawn.
std::vector<CornerHandle> draw_setup(ImDrawList* dl, const MapTransform& t, const SetupOverlay& s) {
  if (s.plan != nullptr) {
    // Filled without anti-aliasing: the triangles' shared edges would show as seams.
    const ImDrawListFlags flags = dl->Flags;
    dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
    for (const PlannedMission& m : s.plan->missions)
      for (const Ring& r : m.regions) {
        std::vector<ImVec2> pts;
        for (const auto& p : r) pts.push_back(im(t.to_pixel(p)));
        for (const auto& tri : triangulate(r))
          dl->AddTriangleFilled(pts[tri[0]], pts[tri[1]], pts[tri[2]],
                                packed(mav_colour(m.id), kPreviewFillAlpha));
      }
    dl->Flags = flags;
  }
  const ArenaView& a = s.arena.view;
  draw_arena(dl, t, a, false);
  if (s.plan != nullptr) {
    for (const PlannedMission& m : s.plan->missions) {
      const Rgba c = mav_colour(m.id);
      for (const auto& r : m.regions) polyline(dl, t, r, packed(c, 200), true, 1.5f);
      polyline(dl, t, m.path, packed(c, 150), false, 1);
      dl->AddCircle(im(t.to_pixel(m.launch)), 4, packed(c), 12, 1.5f);
    }
  }
  std::vector<CornerHandle> handles;
  const auto corners = [&](const Ring& ring, bool keepout, std::size_t k, ImU32 colour) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const ImVec2 p = im(t.to_pixel(ring[i]));
      dl->AddRectFilled({p.x - 4, p.y - 4}, {p.x + 4, p.y + 4}, IM_COL32(255, 255, 255, 255));
      dl->AddRect({p.x - 4, p.y - 4}, {p.x + 4, p.y + 4}, colour, 0, 0, 1.5f);
      handles.push_back({Corner{keepout, k, i}, p.x, p.y});
    }
  };
  corners(a.boundary, false, 0, IM_COL32(60, 60, 60, 255));
  for (std::size_t k = 0; k < a.keepouts.size(); ++k)
    corners(a.keepouts[k], true, k, packed(kFaultColour));
  return handles;
}

}  // namespace

std::vector<std::array<std::size_t, 3>> triangulate(const Ring& ring) {
  std::vector<std::array<std::size_t, 3>> out;
  const std::size_t n = ring.size();
  if (n < 3) return out;
  double area2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = ring[i];
    const auto& b = ring[(i + 1) % n];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const double orientation = area2 >= 0 ? 1 : -1;
  const auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    const Eigen::Vector2d u = ring[b] - ring[a], v = ring[c] - ring[a];
    return orientation * (u.x() * v.y() - u.y() * v.x());
  };
  // Ear clipping: a convex corner whose triangle holds no other corner is cut off.
  std::vector<std::size_t> left(n);
  for (std::size_t i = 0; i < n; ++i) left[i] = i;
  while (left.size() > 3) {
    const std::size_t m = left.size();
    bool cut = false;
    for (std::size_t k = 0; k < m && !cut; ++k) {
      const std::size_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (cross(a, b, c) <= 0) continue;
      bool empty = true;
      for (const std::size_t q : left) {
        if (q == a || q == b || q == c) continue;
        if (cross(a, b, q) >= 0 && cross(b, c, q) >= 0 && cross(c, a, q) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
      cut = true;
    }
    // A degenerate ring (collinear or self-touching corners): the rest as a fan.
    if (!cut) {
      for (std::size_t k = 1; k + 1 < left.size(); ++k)
        out.push_back({left[0], left[k], left[k + 1]});
      return out;
    }
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

MapDrawn draw_map(const ConsoleModel& model, const FleetSnapshot& fleet,
                  const SetupOverlay* setup) {
  MapDrawn drawn;
  std::vector<MavMark>& marks = drawn.mavs;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 end{origin.x + avail.x, origin.y + avail.y};
  drawn.x0 = origin.x;
  drawn.y0 = origin.y;
  drawn.x1 = end.x;
  drawn.y1 = end.y;
  dl->AddRectFilled(origin, end, packed(kMapBackground));
  ImGui::Dummy(avail);
  const auto extent = map_extent(model, fleet, setup);
  if (!extent) {
    dl->AddText({origin.x + 10, origin.y + 10}, packed(kStaleColour),
                "no arena, mission or position heard yet");
    return drawn;
  }
  const MapTransform t(extent->first, extent->second, {origin.x, origin.y}, {end.x, end.y});
  drawn.transform = t;
  dl->PushClipRect(origin, end, true);
  if (setup != nullptr) drawn.handles = draw_setup(dl, t, *setup);
  if (const auto& a = model.arena(); a && setup == nullptr) {
    draw_arena(dl, t, *a, true);
  }
  for (const auto& [id, m] : setup == nullptr ? model.missions() : kNoMissions) {
    const Rgba c = mav_colour(id);
    for (const auto& r : m.regions) polyline(dl, t, r, packed(c, 140), true, 2);
    polyline(dl, t, m.path, packed(c, 90), false, 1);
    const MavView* v = fleet.mav(id);
    if (v != nullptr && v->mission_id == m.mission_id && v->waypoint_index > 0) {
      const auto n = std::min(m.path.size(), static_cast<std::size_t>(v->waypoint_index) + 1);
      polyline(dl, t, Ring(m.path.begin(), m.path.begin() + static_cast<std::ptrdiff_t>(n)),
               packed(c, 220), false, 2.5f);
    }
    const ImVec2 l = im(t.to_pixel(m.launch));
    dl->AddCircle(l, 4, packed(c), 12, 1.5f);
  }
  for (const auto& [id, trail] : model.trails()) {
    polyline(dl, t, Ring(trail.begin(), trail.end()), packed(mav_colour(id), 170), false, 1.5f);
  }
  for (const auto& [key, o] : model.objects()) {
    using R = aerie_msgs::object_report_t;
    if (o.event == R::LOST) continue;
    const ImVec2 p = im(t.to_pixel(o.position));
    const ImU32 c = packed(object_colour(o.colour));
    if (o.event == R::DELIVERED || o.event == R::DROPPED_IN_ZONE)
      dl->AddRectFilled({p.x - 3, p.y - 3}, {p.x + 3, p.y + 3}, c);
    else if (o.event == R::PICKED)
      dl->AddCircle(p, 5, c, 12, 2);
    else
      dl->AddCircleFilled(p, 3.5f, c);
  }
  for (const MavView& m : fleet.mavs) {
    if (!m.has_odometry) continue;
    const Eigen::Vector2d p = t.to_pixel(m.position.head<2>());
    // Heading along the velocity (north up on screen: y flips); east when hovering.
    Eigen::Vector2d dir(m.velocity.x(), -m.velocity.y());
    dir = dir.norm() > 0.1 ? dir.normalized() : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d side(-dir.y(), dir.x());
    const double s = 11;
    const Eigen::Vector2d tip = p + dir * s;
    const Eigen::Vector2d left = p - dir * s * 0.6 + side * s * 0.6;
    const Eigen::Vector2d right = p - dir * s * 0.6 - side * s * 0.6;
    const ImU32 c = m.link == LinkState::kUp ? packed(mav_colour(m.id)) : packed(kStaleColour);
    dl->AddTriangleFilled(im(tip), im(left), im(right), c);
    dl->AddTriangle(im(tip), im(left), im(right), IM_COL32(0, 0, 0, 255), 1);
    const std::string label = std::to_string(m.id);
    dl->AddText({static_cast<float>(p.x() + s), static_cast<float>(p.y() - 2 * s)},
                IM_COL32(255, 255, 255, 255), label.c_str());
    marks.push_back({m.id, static_cast<float>(p.x()), static_cast<float>(p.y())});
  }
  dl->PopClipRect();
  return drawn;
}

}  // namespace aerie::console
