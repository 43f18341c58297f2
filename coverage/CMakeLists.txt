# Arena input and coverage planning. CGAL stays inside few .cpp files of this folder.
add_library(aerie_coverage arena.cpp polygon.cpp)
target_link_libraries(aerie_coverage
  PUBLIC aerie_protocol Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json aerie_warnings)
