# On-board autonomy stack. The agent never links ground-station libraries.
add_subdirectory(hal)
add_subdirectory(perception)
add_subdirectory(tracking)

add_library(aerie_agent
  agent_node.cpp
  agent_params.cpp
  control/collision_avoidance.cpp
  control/loop_timing.cpp
  control/tracking_controller.cpp
  delivery/delivery.cpp
  estimation/eskf.cpp
  estimation/estimator_node.cpp
  fleet/ground_link.cpp
  fleet/rtcm_udp_link.cpp
  landing/platform_landing.cpp
  mission/mission_machine.cpp
  navigation/navigator.cpp
  pickup/object_search.cpp
  pickup/servo.cpp
  pickup/target_choice.cpp)
target_include_directories(aerie_agent PUBLIC ${PROJECT_SOURCE_DIR})
# Challenge 3 looks through the camera: detection (OpenCV core + imgproc) and tracking run on
# board, and delivery asks the drop-box semaphore; Challenge 1 lands with aerie_landing (the
# landing task, landing/platform_landing.cpp, is the node's part and lives here); still nothing
# of the simulator or the ground station.
find_package(Threads REQUIRED)
target_link_libraries(aerie_agent PUBLIC aerie_protocol aerie_hal aerie_semaphore aerie_perception
                      aerie_tracking aerie_landing Eigen3::Eigen Threads::Threads
                      PRIVATE aerie_warnings)

# Challenge 1 perception and tracking (agent/landing/README.md): OpenCV core, imgproc and the
# contrib module ximgproc (EDLines), Eigen; nothing of the simulator.
find_package(OpenCV REQUIRED core imgproc ximgproc)
add_library(aerie_landing
  landing/camera_model.cpp
  landing/cross_detector.cpp
  landing/deck_plane.cpp
  landing/deck_segments.cpp
  landing/detection_footprint.cpp
  landing/interception_planner.cpp
  landing/landing_machine.cpp
  landing/lidar_safety.cpp
  landing/line_segments.cpp
  landing/motion_primitive.cpp
  landing/outlier_rejection.cpp
  landing/platform_detector.cpp
  landing/platform_filter.cpp
  landing/platform_search.cpp
  landing/quad_detector.cpp
  landing/track.cpp)
target_include_directories(aerie_landing PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(aerie_landing SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(aerie_landing PUBLIC aerie_protocol aerie_hal Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE aerie_warnings)

add_executable(aerie-agent main.cpp)
# The HAL's backends (agent/hal/): protocol + Eigen, no world, no OpenCV.
target_link_libraries(aerie-agent PRIVATE aerie_agent aerie_hal_backends CLI11::CLI11
                      aerie_warnings)
