// The console on a display: a GLFW window with an OpenGL 3.3 core context and Dear ImGui's GLFW
// and OpenGL 3 backends. Owns an ImGui context of its own.
#pragma once

#include <functional>
#include <memory>
#include <string>

struct GLFWwindow;
struct ImGuiContext;

namespace aerie::console {

class ConsoleWindow {
 public:
  // @throws std::runtime_error when GLFW cannot start (no display) or make the window.
  ConsoleWindow(int width, int height, const std::string& title);
  ~ConsoleWindow();
  ConsoleWindow(const ConsoleWindow&) = delete;
  ConsoleWindow& operator=(const ConsoleWindow&) = delete;

  // Whether the user has not closed the window.
  bool open() const;
  // Handles the window's pending input, then draws one frame of `draw` (called between
  // ImGui::NewFrame and ImGui::Render) and shows it (at the display's refresh rate at most).
  void frame(const std::function<void()>& draw);

  // Whether a display can be used (GLFW initialises); false on a headless machine.
  static bool display_available();

 private:
  GLFWwindow* window_ = nullptr;
  ImGuiContext* imgui_ = nullptr;
};

}  // namespace aerie::console
