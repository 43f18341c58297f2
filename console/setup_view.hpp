// The arena set-up window, as the web page's: an arena file to load, "on the map" (the map shows
// the arena being set up and its plan preview instead of the running plan; its corners are
// handles to drag, and a drop posts the edited arena), MAV count, altitude and step, field of
// view and overlap, "plan", "send missions", "running arena" (start again from the arena being
// flown); the planner's figures and per-MAV share; the ground station's newest answer.
//
// Everything goes through a SetupClient (the ground station's dashboard API); this is its view
// and the operator's inputs. Every call on the console's thread.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "console/map_view.hpp"
#include "console/setup_client.hpp"

namespace aerie::console {

class SetupPanel {
 public:
  // @pre client outlives the panel.
  explicit SetupPanel(SetupClient& client);
  ~SetupPanel() { *alive_ = false; }
  SetupPanel(const SetupPanel&) = delete;
  SetupPanel& operator=(const SetupPanel&) = delete;

  // Whether the map shows the set-up (set once an arena is loaded or planned, cleared once the
  // missions are sent, and by the operator's check box).
  bool on_map() const { return on_map_ && client_.arena().has_value(); }
  // The map's overlay while on_map(), else null. Valid until the client's next answer.
  std::optional<SetupOverlay> overlay() const;

  // Loads `file` into the set-up, and plans it with the ground station's defaults once loaded
  // when `plan` (what `aerie-console --setup-arena` does).
  void open(const std::filesystem::path& file, bool plan);

  // Draws the window's contents (the current ImGui window).
  void draw();
  // Dragging the set-up's corners on the map just drawn (`drawn` from draw_map with overlay());
  // a drop posts the edited arena. Call after draw_map, in the map's window.
  void edit_on_map(const MapDrawn& drawn);

 private:
  enum class Asked { kNothing, kShow, kHide };
  // Asks through the client; once it has succeeded the map shows the set-up or not.
  void after(Asked asked);
  void take_defaults();

  SetupClient& client_;
  std::array<char, 1024> path_{};
  PlanInputs inputs_;
  bool inputs_set_ = false;
  bool on_map_ = false;
  std::optional<Corner> dragging_;
  Eigen::Vector2d drag_to_{0, 0};
  // Set false when the panel goes, so that an answer arriving later touches nothing.
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

}  // namespace aerie::console
