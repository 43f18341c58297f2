// One frame of the console: the map, the fleet table, mission control, the arena set-up, the RTK
// panel and the event log, laid out as fixed windows over the whole display (map left, table
// right, mission control and the set-up side by side below it, RTK and events at the bottom), and
// a status line (the fleet's totals, the ground station's heartbeat). The same frame is drawn in
// a window and offscreen.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "console/console_model.hpp"
#include "console/controls.hpp"
#include "console/events_view.hpp"
#include "console/map_view.hpp"
#include "console/setup_view.hpp"
#include "console/table_view.hpp"

namespace aerie::console {

// A rectangle of the frame, in pixels.
struct PixelRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Where the frame drew what, in pixels of the frame (origin top left): the fleet table's rows,
// the MAVs on the map, the map itself and its enu transform, the set-up's window and whether the
// map showed the set-up. Written beside a snapshot (`--layout`) for scripts and tests, as the
// web page's data-mavs.
struct FrameLayout {
  float width = 0, height = 0;
  std::vector<RowRect> table_rows;
  std::vector<MavMark> map_mavs;
  PixelRect map;
  std::optional<MapTransform> map_transform;
  std::optional<PixelRect> setup_window;  // unset without a set-up
  bool setup_on_map = false;
};

// {"width", "height", "table_rows": [{"id", "x0", "y0", "x1", "y1"}], "map_mavs": [{"id", "x",
// "y"}], "map": {"x0", "y0", "x1", "y1", "pixels_per_metre", "world_centre": [e, n],
// "pixel_centre": [x, y]} (a pixel is pixel_centre + (enu - world_centre) * pixels_per_metre with
// y flipped; no transform keys when nothing was drawn), "setup_window": {"x0", ...} or null,
// "setup_on_map"}.
nlohmann::json layout_json(const FrameLayout& layout);

class ConsoleFrame {
 public:
  // `controls` may be null (no mission control window), `setup` too (no set-up window).
  // @pre model, controls and setup outlive it.
  ConsoleFrame(ConsoleModel& model, MissionControls* controls, SetupPanel* setup = nullptr);

  // Draws the frame with ImGui (between ImGui::NewFrame() and ImGui::Render()) over a display
  // of io.DisplaySize.
  FrameLayout draw();

 private:
  ConsoleModel& model_;
  MissionControls* controls_;
  SetupPanel* setup_;
  EventFilter filter_;
};

}  // namespace aerie::console
