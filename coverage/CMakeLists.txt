# Arena input and coverage planning. CGAL stays inside few .cpp files of this folder.
add_library(aerie_coverage
  arena.cpp
  coverage_check.cpp
  decomposition.cpp
  flight_time.cpp
  free_area.cpp
  free_space.cpp
  lanes.cpp
  lawnmower.cpp
  plan_io.cpp
  sharing.cpp
  planner.cpp
  polygon.cpp)
target_link_libraries(aerie_coverage
  PUBLIC aerie_protocol Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json CGAL::CGAL aerie_warnings)
