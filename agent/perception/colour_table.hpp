// Colour classification of pixels by a lookup table: every BGR value, quantised to 5 bits per
// channel (32 768 bins, 32 KiB, cache resident), maps to the object colour whose L*a*b* box
// (agent/perception/perception_params.hpp) contains the bin's centre after the white balance.
// Building the table does the L*a*b* conversion once per bin, so classifying a pixel is one
// load instead of a per-pixel colour conversion and five box tests. Where two boxes overlap, the
// bin goes to the colour whose box centre is nearer (distances in units of each box's half
// sides). A bin is 8 levels wide per channel: a box edge is honoured to +-4 levels.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "agent/perception/perception_params.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::perception {

// The object colours, with the values of aerie_msgs::object_color_t (kUnknown = 0: no colour).
AERIE_ENUM(Colour, std::int8_t, kUnknown, kRed, kGreen, kBlue, kYellow, kOrange);
inline constexpr int kColourCount = 5;  // kRed .. kOrange

// "red", "green", ... ("unknown" for kUnknown), as `aerie detect` writes them.
std::string colour_label(Colour c);

class ColourTable {
 public:
  static constexpr int kBits = 5;
  static constexpr int kShift = 8 - kBits;

  // From the white balance and the colour boxes of `config`.
  explicit ColourTable(const PerceptionConfig& config);

  // The colour of one pixel (8-bit B, G, R).
  Colour classify(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
    return static_cast<Colour>(table_[index(b, g, r)]);
  }
  static std::size_t index(std::uint8_t b, std::uint8_t g, std::uint8_t r) {
    return (static_cast<std::size_t>(b >> kShift) << (2 * kBits)) |
           (static_cast<std::size_t>(g >> kShift) << kBits) | static_cast<std::size_t>(r >> kShift);
  }
  const std::uint8_t* data() const { return table_.data(); }

 private:
  std::array<std::uint8_t, std::size_t{1} << (3 * kBits)> table_{};
};

}  // namespace aerie::perception
