// A rendered frame as an image in memory (8-bit RGBA, rows top to bottom) and its PNG file
// (written with stb_image_write from Debian's libstb, whole or not at all).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace aerie::console {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top

  // The pixel at column x, row y. @pre 0 <= x < width, 0 <= y < height.
  const std::uint8_t* at(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(x)) *
                             4;
  }
};

// Writes `image` as a PNG file, atomically. @throws std::runtime_error naming the file.
void write_png(const std::filesystem::path& file, const Image& image);

// Reads a PNG file as RGBA. @throws std::runtime_error naming the file and what is wrong.
Image read_png(const std::filesystem::path& file);

}  // namespace aerie::console
