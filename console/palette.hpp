// The colours every view of the console shares: one per MAV (the same on the map and in the
// table), and the state colours of values (normal, stale grey, fault red). RGBA, 0..255.
#pragma once

#include <array>
#include <cstdint>

namespace aerie::console {

using Rgba = std::array<std::uint8_t, 4>;

// The colour of MAV `id` (ids beyond the palette repeat it).
Rgba mav_colour(int id);

inline constexpr Rgba kTextColour{230, 230, 230, 255};
inline constexpr Rgba kStaleColour{128, 128, 128, 255};
inline constexpr Rgba kFaultColour{255, 64, 64, 255};
inline constexpr Rgba kOkColour{80, 220, 100, 255};
// The map's ground, and the opacity of a planned region's fill over it (in the MAV's colour).
inline constexpr Rgba kMapBackground{24, 28, 34, 255};
inline constexpr std::uint8_t kPreviewFillAlpha = 90;

// As ImGui's packed colour (IM_COL32).
std::uint32_t packed(const Rgba& c, std::uint8_t alpha = 255);

}  // namespace aerie::console
