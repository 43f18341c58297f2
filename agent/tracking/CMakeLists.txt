# Multi-target tracking of the arena objects (Eigen only).
add_library(aerie_tracking
  hungarian.cpp
  object_tracker.cpp)
target_include_directories(aerie_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_tracking PUBLIC Eigen3::Eigen PRIVATE aerie_warnings)
