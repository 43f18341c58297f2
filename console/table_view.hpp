// The fleet table: one row per MAV of the fleet snapshot, its cells as text with a state each.
// A row is stale (every cell grey) when its link is not UP or nothing was heard for
// kStaleAfterS; a cell is a fault (red) for a lost link, an autonomous fallback, an estimator not
// OK, a battery under kLowBattery or RTK corrections older than kOldCorrectionsS; the same rules
// as the web dashboard's table (web/README.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "console/palette.hpp"
#include "groundstation/fleet_view.hpp"

namespace aerie::console {

enum class CellState { kNormal, kStale, kFault };

struct TableCell {
  std::string text;
  CellState state = CellState::kNormal;
};

inline constexpr double kStaleAfterS = 2.0;       // [s] link age
inline constexpr double kLowBattery = 0.2;        // [-] state of charge
inline constexpr double kOldCorrectionsS = 10.0;  // [s] RTK correction age

// The column headers, in order.
const std::vector<std::string>& table_columns();

// Whether the row of `mav` is stale.
bool row_stale(const MavView& mav);

// The cells of `mav`'s row, one per column.
std::vector<TableCell> row_cells(const MavView& mav);

// The colour a cell is drawn in (a stale row's cells grey, faults red in a stale row too).
Rgba cell_colour(const TableCell& cell, bool stale);

// Where one row was drawn, in pixels of the frame (top left origin).
struct RowRect {
  int id = 0;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Draws the table into the current ImGui window; returns each row's rectangle.
std::vector<RowRect> draw_table(const FleetSnapshot& snapshot);

}  // namespace aerie::console
