#include "console/palette.hpp"

#include <imgui.h>

namespace aerie::console {

Rgba mav_colour(int id) {
  // Distinct on the dark background and from the fault red and stale grey.
  static constexpr std::array<Rgba, 8> kPalette{{{66, 165, 245, 255},
                                                 {255, 202, 40, 255},
                                                 {171, 71, 188, 255},
                                                 {38, 198, 218, 255},
                                                 {255, 112, 67, 255},
                                                 {156, 204, 101, 255},
                                                 {236, 64, 122, 255},
                                                 {141, 110, 99, 255}}};
  const auto n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((id - 1) % n + n) % n)];
}

std::uint32_t packed(const Rgba& c, std::uint8_t alpha) {
  return IM_COL32(c[0], c[1], c[2], alpha);
}

}  // namespace aerie::console
