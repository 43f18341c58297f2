// Console frames without a display: an OpenGL 3.3 core context on Mesa's EGL surfaceless
// platform (llvmpipe when there is no GPU), a framebuffer object of the frame's size, Dear
// ImGui's OpenGL 3 backend drawing into it, and the pixels read back as an Image. Owns an ImGui
// context of its own, current while it renders.
#pragma once

#include <functional>
#include <memory>

#include "console/frame_image.hpp"

namespace aerie::console {

class OffscreenRenderer {
 public:
  // @throws std::runtime_error saying what is missing (no EGL surfaceless display, no OpenGL 3.3
  //         context, an incomplete framebuffer). @pre width and height in 1..8192.
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Runs `frames` ImGui frames of `draw` (each between NewFrame and Render; ImGui settles a
  // layout such as a table's column widths over its first frames) and returns the last one.
  // @pre frames >= 1.
  Image render(const std::function<void()>& draw, int frames = 3);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Gl;
  int width_, height_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace aerie::console
