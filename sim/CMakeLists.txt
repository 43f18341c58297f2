# Software-in-the-loop world and the HAL's simulated backend: protocol/, the HAL interface
# (aerie_hal), the simulator link of agent/hal/ (aerie_hal_sim) and OpenCV, nothing else.

# The camera of an agent process (RemoteCamera: renders from the published world state) with the
# renderer and the scenario it reads; OpenCV core + imgproc, still no world. An agent without a
# camera links aerie_hal_sim alone.
find_package(OpenCV REQUIRED core imgproc)
add_library(aerie_sim_camera_link
  camera.cpp
  remote_camera.cpp
  scenario.cpp
  scenario_keys.cpp)
target_link_libraries(aerie_sim_camera_link PUBLIC aerie_hal_sim aerie_protocol ${OpenCV_LIBS}
                      PRIVATE aerie_warnings)
target_include_directories(aerie_sim_camera_link SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_library(aerie_sim
  follower_lag.cpp
  hal_server.cpp
  rtcm_base.cpp
  sim_hal.cpp
  world.cpp)
target_link_libraries(aerie_sim PUBLIC aerie_protocol aerie_hal aerie_hal_sim aerie_sim_camera_link
                      PRIVATE PkgConfig::GEOGRAPHICLIB aerie_warnings)

add_executable(aerie-sim main.cpp)
target_link_libraries(aerie-sim PRIVATE aerie_sim CLI11::CLI11 aerie_warnings)
