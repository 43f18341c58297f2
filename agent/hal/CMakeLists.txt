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

# Every backend behind one name-to-backend table (`aerie-agent --hal NAME`).
add_library(aerie_hal_backends hal_factory.cpp)
target_link_libraries(aerie_hal_backends PUBLIC aerie_hal aerie_protocol
                      PRIVATE aerie_hal_sim aerie_warnings)
