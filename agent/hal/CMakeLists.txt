# The hardware interface and its backends.

# The interface alone (hal.hpp): what the autonomy stack and the simulator's world are written
# against.
add_library(aerie_hal INTERFACE)
target_include_directories(aerie_hal INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_hal INTERFACE aerie_protocol Eigen3::Eigen)

# The simulator backend: RemoteHal and the wire form of the HAL (sim_link), which aerie-sim's
# HalServer also speaks. Protocol + Eigen only: no world, no OpenCV.
add_library(aerie_hal_sim
  sim/remote_hal.cpp
  sim/sim_link.cpp)
target_link_libraries(aerie_hal_sim PUBLIC aerie_hal aerie_protocol Eigen3::Eigen
                      PRIVATE aerie_warnings)

# The simulator backend's camera driver: the scenario's camera settings, the renderer and
# RemoteCamera (renders in the agent's process from the published world state). OpenCV core +
# imgproc; still no world. aerie-sim's SimHal renders with the same renderer.
find_package(OpenCV REQUIRED core imgproc)
add_library(aerie_hal_sim_camera
  sim/camera_params.cpp
  sim/camera_renderer.cpp
  sim/frame_renderer.cpp
  sim/remote_camera.cpp)
find_package(Threads REQUIRED)
target_link_libraries(aerie_hal_sim_camera PUBLIC aerie_hal_sim aerie_protocol ${OpenCV_LIBS}
                      PRIVATE Threads::Threads aerie_warnings)
target_include_directories(aerie_hal_sim_camera SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Every backend behind one name-to-backend table (`aerie-agent --hal NAME`).
add_library(aerie_hal_backends hal_factory.cpp)
target_link_libraries(aerie_hal_backends PUBLIC aerie_hal aerie_protocol
                      PRIVATE aerie_hal_sim aerie_hal_sim_camera aerie_warnings)
