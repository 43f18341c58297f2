# On-board autonomy stack. The agent never links ground-station libraries.
add_subdirectory(hal)
add_subdirectory(perception)
add_subdirectory(tracking)

add_library(aerie_agent
  agent_node.cpp
  agent_params.cpp
  control/collision_avoidance.cpp
  control/tracking_controller.cpp
  estimation/eskf.cpp
  estimation/estimator_node.cpp
  fleet/ground_link.cpp
  fleet/rtcm_udp_link.cpp
  mission/mission_machine.cpp
  navigation/navigator.cpp)
target_include_directories(aerie_agent PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_agent PUBLIC aerie_protocol aerie_hal Eigen3::Eigen
                      PRIVATE aerie_warnings)

add_executable(aerie-agent main.cpp)
# The HAL's backends (agent/hal/): protocol + Eigen, no world, no OpenCV.
target_link_libraries(aerie-agent PRIVATE aerie_agent aerie_hal_backends CLI11::CLI11
                      aerie_warnings)
