# The operator's native console (Dear ImGui from Debian's libimgui-dev, with its GLFW and OpenGL 3
# backends; offscreen through Mesa's EGL surfaceless platform; PNG through libstb).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

add_library(aerie_console
  console_frame.cpp
  console_model.cpp
  console_window.cpp
  controls.cpp
  events_view.cpp
  frame_image.cpp
  map_view.cpp
  offscreen_renderer.cpp
  palette.cpp
  rtk_view.cpp
  setup_client.cpp
  setup_view.cpp
  table_view.cpp)
target_include_directories(aerie_console PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_console
  PUBLIC aerie_groundstation PkgConfig::IMGUI nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::GLFW OpenGL::EGL OpenGL::GL ${CMAKE_DL_LIBS} aerie_warnings)

add_executable(aerie-console main.cpp)
target_link_libraries(aerie-console PRIVATE aerie_console CLI11::CLI11 aerie_warnings)
