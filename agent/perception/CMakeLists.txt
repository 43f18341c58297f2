# Object detection and its inverse projection (OpenCV core + imgproc, Eigen). The agent links it
# (agent/pickup/); the agent binary may link OpenCV, never the simulator's renderer or world.
find_package(OpenCV REQUIRED core imgproc)
add_library(aerie_perception
  colour_table.cpp
  detector.cpp
  inverse_projection.cpp
  object_observer.cpp
  perception_params.cpp
  shape.cpp)
target_include_directories(aerie_perception PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(aerie_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(aerie_perception PUBLIC aerie_protocol aerie_hal Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE aerie_warnings)
