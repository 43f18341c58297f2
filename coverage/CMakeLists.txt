# Arena input and coverage planning. CGAL stays inside few .cpp files of this folder:
# free_area.cpp, decomposition.cpp, coverage_check.cpp and segment_check.cpp.
add_library(aerie_coverage
  arena.cpp
  balancing.cpp
  coverage_check.cpp
  decomposition.cpp
  flight_time.cpp
  free_area.cpp
  free_space.cpp
  lanes.cpp
  lawnmower.cpp
  plan.cpp
  plan_io.cpp
  planner.cpp
  polygon.cpp
  routing.cpp
  segment_check.cpp
  sharing.cpp
  strategies.cpp
  visit_order.cpp)
target_link_libraries(aerie_coverage
  PUBLIC aerie_protocol Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json CGAL::CGAL aerie_warnings)
