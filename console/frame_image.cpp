#include "console/frame_image.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "protocol/atomic_file.hpp"

namespace aerie::console {

void write_png(const std::filesystem::path& file, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4)
    throw std::runtime_error(file.string() + ": not a whole RGBA image to write");
  std::string png;
  const int ok = stbi_write_png_to_func(
      [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<std::size_t>(size));
      },
      &png, image.width, image.height, 4, image.rgba.data(), image.width * 4);
  if (ok == 0 || png.empty()) throw std::runtime_error(file.string() + ": PNG encoding failed");
  write_file_atomically(file, png);
}

Image read_png(const std::filesystem::path& file) {
  int w = 0, h = 0, n = 0;
  std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load(file.c_str(), &w, &h, &n, 4),
                                                 stbi_image_free);
  if (!data) throw std::runtime_error(file.string() + ": " + stbi_failure_reason());
  Image image{w, h, {}};
  image.rgba.assign(data.get(), data.get() + static_cast<std::size_t>(w) * h * 4);
  return image;
}

}  // namespace aerie::console
