#include "console/offscreen_renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <stdexcept>
#include <string>

namespace aerie::console {

namespace {

std::string egl_error(const char* what) {
  return std::string("offscreen rendering: ") + what + " (EGL error 0x" + [] {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04x", static_cast<unsigned>(eglGetError()));
    return std::string(buf);
  }() + "; Mesa's EGL, libegl-mesa0, provides the surfaceless platform)";
}

template <class F>
F gl_function(const char* name) {
  auto f = reinterpret_cast<F>(eglGetProcAddress(name));
  if (f == nullptr) throw std::runtime_error(std::string("offscreen rendering: no ") + name);
  return f;
}

}  // namespace

struct OffscreenRenderer::Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint framebuffer = 0, colour = 0;
  PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers = nullptr;
  PFNGLDELETERENDERBUFFERSPROC delete_renderbuffers = nullptr;
  ImGuiContext* imgui = nullptr;
  bool backend = false;

  ~Gl() {
    if (context != EGL_NO_CONTEXT) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
    if (imgui != nullptr) {
      ImGui::SetCurrentContext(imgui);
      if (backend) ImGui_ImplOpenGL3_Shutdown();
      ImGui::DestroyContext(imgui);
    }
    if (framebuffer != 0) delete_framebuffers(1, &framebuffer);
    if (colour != 0) delete_renderbuffers(1, &colour);
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    // The display stays initialised: EGL hands every renderer of the process the same one.
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height)
    : width_(width), height_(height), gl_(std::make_unique<Gl>()) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw std::runtime_error("offscreen rendering: frame size " + std::to_string(width) + "x" +
                             std::to_string(height) + " out of 1..8192");
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) throw std::runtime_error(egl_error("no eglGetPlatformDisplayEXT"));
  gl_->display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (gl_->display == EGL_NO_DISPLAY || eglInitialize(gl_->display, &major, &minor) != EGL_TRUE) {
    gl_->display = EGL_NO_DISPLAY;
    throw std::runtime_error(egl_error("no EGL surfaceless display"));
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE)
    throw std::runtime_error(egl_error("EGL cannot bind OpenGL"));
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  // EGL_KHR_no_config_context: the frame lives in a framebuffer object, no surface to match.
  gl_->context = eglCreateContext(gl_->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (gl_->context == EGL_NO_CONTEXT)
    throw std::runtime_error(egl_error("no OpenGL 3.3 core context"));
  if (eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context) != EGL_TRUE)
    throw std::runtime_error(egl_error("cannot make the context current"));

  auto gen_framebuffers = gl_function<PFNGLGENFRAMEBUFFERSPROC>("glGenFramebuffers");
  auto bind_framebuffer = gl_function<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer");
  auto gen_renderbuffers = gl_function<PFNGLGENRENDERBUFFERSPROC>("glGenRenderbuffers");
  auto bind_renderbuffer = gl_function<PFNGLBINDRENDERBUFFERPROC>("glBindRenderbuffer");
  auto storage = gl_function<PFNGLRENDERBUFFERSTORAGEPROC>("glRenderbufferStorage");
  auto attach = gl_function<PFNGLFRAMEBUFFERRENDERBUFFERPROC>("glFramebufferRenderbuffer");
  auto status = gl_function<PFNGLCHECKFRAMEBUFFERSTATUSPROC>("glCheckFramebufferStatus");
  gl_->delete_framebuffers = gl_function<PFNGLDELETEFRAMEBUFFERSPROC>("glDeleteFramebuffers");
  gl_->delete_renderbuffers = gl_function<PFNGLDELETERENDERBUFFERSPROC>("glDeleteRenderbuffers");
  gen_framebuffers(1, &gl_->framebuffer);
  bind_framebuffer(GL_FRAMEBUFFER, gl_->framebuffer);
  gen_renderbuffers(1, &gl_->colour);
  bind_renderbuffer(GL_RENDERBUFFER, gl_->colour);
  storage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  attach(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl_->colour);
  if (status(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("offscreen rendering: the framebuffer is incomplete");

  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  gl_->imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(gl_->imgui);  // CreateContext makes it current only when none is
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is the console's, never a saved one
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  ImGui::StyleColorsDark();
  gl_->backend = ImGui_ImplOpenGL3_Init("#version 330");
  ImGui::SetCurrentContext(previous != nullptr ? previous : gl_->imgui);
  if (!gl_->backend) throw std::runtime_error("offscreen rendering: ImGui's OpenGL 3 backend");
}

OffscreenRenderer::~OffscreenRenderer() = default;

Image OffscreenRenderer::render(const std::function<void()>& draw, int frames) {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(gl_->imgui);
  eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context);
  ImGuiIO& io = ImGui::GetIO();
  for (int i = 0; i < std::max(frames, 1); ++i) {
    io.DeltaTime = 1.0f / 30.0f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    draw();
    ImGui::Render();
    glViewport(0, 0, width_, height_);
    glClearColor(0.06f, 0.06f, 0.07f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  glFinish();
  Image image{width_, height_, {}};
  image.rgba.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4);
  std::vector<std::uint8_t> rows(image.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // OpenGL's rows go bottom up.
  const std::size_t stride = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::copy_n(rows.data() + static_cast<std::size_t>(height_ - 1 - y) * stride, stride,
                image.rgba.data() + static_cast<std::size_t>(y) * stride);
  // Blending leaves partial alpha in the framebuffer; the frame on screen is opaque.
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  ImGui::SetCurrentContext(previous != nullptr ? previous : gl_->imgui);
  return image;
}

}  // namespace aerie::console
