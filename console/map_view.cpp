#include "console/map_view.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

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
                                                                      const FleetSnapshot& fleet) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-INFINITY);
  auto take = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  if (model.arena() && !model.arena()->boundary.empty()) {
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

}  // namespace

std::vector<MavMark> draw_map(const ConsoleModel& model, const FleetSnapshot& fleet) {
  std::vector<MavMark> marks;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 end{origin.x + avail.x, origin.y + avail.y};
  dl->AddRectFilled(origin, end, IM_COL32(24, 28, 34, 255));
  ImGui::Dummy(avail);
  const auto extent = map_extent(model, fleet);
  if (!extent) {
    dl->AddText({origin.x + 10, origin.y + 10}, packed(kStaleColour),
                "no arena, mission or position heard yet");
    return marks;
  }
  const MapTransform t(extent->first, extent->second, {origin.x, origin.y}, {end.x, end.y});
  dl->PushClipRect(origin, end, true);
  if (const auto& a = model.arena()) {
    polyline(dl, t, a->boundary, IM_COL32(220, 220, 220, 255), true, 2);
    for (const auto& h : a->holes) polyline(dl, t, h, IM_COL32(160, 160, 160, 255), true, 1);
    for (const auto& k : a->keepouts) polyline(dl, t, k, packed(kFaultColour), true, 2);
    polyline(dl, t, a->dropping_zone, IM_COL32(250, 150, 30, 255), true, 1);
    const ImVec2 box = im(t.to_pixel(a->dropbox));
    dl->AddRect({box.x - 5, box.y - 5}, {box.x + 5, box.y + 5}, IM_COL32(255, 255, 255, 255), 0, 0,
                2);
  }
  for (const auto& [id, m] : model.missions()) {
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
  return marks;
}

}  // namespace aerie::console
