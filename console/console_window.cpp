#include "console/console_window.hpp"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <stdexcept>

namespace aerie::console {

namespace {
std::string glfw_error() {
  const char* what = nullptr;
  glfwGetError(&what);
  return what != nullptr ? what : "unknown GLFW error";
}
}  // namespace

bool ConsoleWindow::display_available() {
  if (glfwInit() != GLFW_TRUE) return false;
  glfwTerminate();
  return true;
}

ConsoleWindow::ConsoleWindow(int width, int height, const std::string& title) {
  if (glfwInit() != GLFW_TRUE) throw std::runtime_error("no display for a window: " + glfw_error());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    const std::string why = glfw_error();
    glfwTerminate();
    throw std::runtime_error("cannot open an OpenGL 3.3 window: " + why);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().IniFilename = nullptr;  // the layout is the console's own
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330");
}

ConsoleWindow::~ConsoleWindow() {
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(imgui_);
  glfwDestroyWindow(window_);
  glfwTerminate();
}

bool ConsoleWindow::open() const { return glfwWindowShouldClose(window_) == 0; }

void ConsoleWindow::frame(const std::function<void()>& draw) {
  ImGui::SetCurrentContext(imgui_);
  glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  draw();
  ImGui::Render();
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.06f, 0.06f, 0.07f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glfwSwapBuffers(window_);
}

}  // namespace aerie::console
