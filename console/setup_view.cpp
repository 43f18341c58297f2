#include "console/setup_view.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "console/palette.hpp"

namespace aerie::console {

namespace {

ImVec4 im_colour(const Rgba& c) { return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f}; }

constexpr float kGrab = 10;  // [px] how near a corner a press takes it

}  // namespace

SetupPanel::SetupPanel(SetupClient& client) : client_(client) {}

std::optional<SetupOverlay> SetupPanel::overlay() const {
  if (!on_map()) return std::nullopt;
  return SetupOverlay{*client_.arena(), client_.preview() ? &*client_.preview() : nullptr};
}

void SetupPanel::after(Asked asked) {
  if (asked == Asked::kNothing) return;
  on_map_ = asked == Asked::kShow;
}

void SetupPanel::take_defaults() {
  if (inputs_set_ || !client_.defaults()) return;
  inputs_ = *client_.defaults();
  inputs_set_ = true;
}

void SetupPanel::open(const std::filesystem::path& file, bool plan) {
  std::snprintf(path_.data(), path_.size(), "%s", file.string().c_str());
  client_.load_arena_file(file, [this, alive = alive_, plan] {
    if (!*alive) return;
    take_defaults();
    on_map_ = true;
    if (plan)
      client_.plan(inputs_, [this, alive] {
        if (*alive) on_map_ = true;
      });
  });
}

void SetupPanel::draw() {
  take_defaults();
  const auto shown = [this, alive = alive_](Asked asked) {
    return [this, alive, asked] {
      if (*alive) after(asked);
    };
  };
  ImGui::BeginDisabled(client_.busy());
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("load").x - 2 * ImGui::GetStyle().ItemSpacing.x -
                          ImGui::GetStyle().FramePadding.x * 2);
  ImGui::InputTextWithHint("##arena-file", "arena file (GeoJSON or arena YAML)", path_.data(),
                           path_.size());
  ImGui::SameLine();
  if (ImGui::Button("load") && path_[0] != '\0')
    client_.load_arena_file(path_.data(), shown(Asked::kShow));
  bool show = on_map_;
  if (ImGui::Checkbox("on the map (drag corners)", &show)) on_map_ = show;
  ImGui::PushItemWidth(60);
  ImGui::InputInt("MAVs", &inputs_.mavs, 0, 0);
  if (!client_.fleet_ids().empty())
    inputs_.mavs = std::clamp(inputs_.mavs, 1, static_cast<int>(client_.fleet_ids().size()));
  ImGui::SameLine();
  ImGui::InputDouble("altitude m", &inputs_.altitude_m, 0, 0, "%.1f");
  ImGui::SameLine();
  ImGui::InputDouble("step m", &inputs_.altitude_step_m, 0, 0, "%.1f");
  ImGui::InputDouble("field of view deg", &inputs_.fov_deg, 0, 0, "%.0f");
  ImGui::SameLine();
  ImGui::InputDouble("overlap", &inputs_.overlap, 0, 0, "%.2f");
  ImGui::PopItemWidth();
  if (ImGui::Button("plan")) client_.plan(inputs_, shown(Asked::kShow));
  ImGui::SameLine();
  ImGui::BeginDisabled(!client_.preview());
  if (ImGui::Button("send missions")) client_.send(shown(Asked::kHide));
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("running arena")) client_.refresh(shown(Asked::kHide));
  ImGui::EndDisabled();

  const auto& a = client_.answer();
  using S = SetupClient::Answer::State;
  const Rgba c = a.state == S::kAccepted  ? kOkColour
                 : a.state == S::kRefused ? kFaultColour
                                          : kStaleColour;
  ImGui::TextColored(im_colour(c), "%s", a.text.c_str());

  if (!client_.arena()) {
    ImGui::TextColored(im_colour(kStaleColour), "no set-up heard from the ground station");
    return;
  }
  const SetupArena& arena = *client_.arena();
  std::string names;
  for (const auto& n : arena.keepout_names) names += (names.empty() ? "" : ", ") + n;
  const ImVec4 text = im_colour(kTextColour);
  ImGui::TextColored(text, "arena %zu corners, %zu keep-outs (%s)", arena.view.boundary.size(),
                     arena.view.keepouts.size(), names.c_str());
  const auto& p = client_.preview();
  if (!p) {
    ImGui::TextColored(im_colour(kStaleColour), "not planned yet");
    return;
  }
  ImGui::TextColored(text, "area %.0f m2  makespan %.0f s  imbalance %.3f", p->area_m2,
                     p->makespan_s, p->imbalance);
  ImGui::TextColored(text, "path length %.0f m  %s (%s)  planned in %.0f ms", p->total_length_m,
                     p->strategy.c_str(), p->decomposition.c_str(), p->planning_ms);
  for (const PlannedMission& m : p->missions)
    ImGui::TextColored(im_colour(mav_colour(m.id)), "MAV %d  %.1f m up, %.0f m2, %.0f s", m.id,
                       m.altitude_m, m.area_m2, m.time_s);
  for (const auto& w : p->warnings) ImGui::TextColored(im_colour(kFaultColour), "%s", w.c_str());
}

void SetupPanel::edit_on_map(const MapDrawn& drawn) {
  if (!on_map() || !drawn.transform) return;
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;
  const bool inside = m.x >= drawn.x0 && m.x < drawn.x1 && m.y >= drawn.y0 && m.y < drawn.y1;
  if (!dragging_ && inside && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !client_.busy()) {
    const CornerHandle* best = nullptr;
    float best_d = kGrab;
    for (const CornerHandle& h : drawn.handles) {
      const float d = std::hypot(h.x - m.x, h.y - m.y);
      if (d <= best_d) {
        best_d = d;
        best = &h;
      }
    }
    if (best != nullptr) dragging_ = best->corner;
  }
  if (!dragging_) return;
  drag_to_ = drawn.transform->to_enu({m.x, m.y});
  // The corner follows the pointer; the arena changes at the drop, so the map keeps its scale.
  ImGui::GetWindowDrawList()->AddCircle(m, 6, packed(kFaultColour), 12, 2);
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const Corner corner = *dragging_;
    dragging_.reset();
    client_.move_corner(corner, drag_to_);
  }
}

}  // namespace aerie::console
