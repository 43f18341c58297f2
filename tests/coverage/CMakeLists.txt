aerie_test(coverage_test
  SOURCES arena_test.cpp balancing_test.cpp coverage_check_test.cpp decomposition_test.cpp
          free_space_test.cpp lanes_test.cpp lawnmower_test.cpp planner_test.cpp polygon_test.cpp
          segment_check_test.cpp sharing_test.cpp visit_order_test.cpp
  LIBS aerie_coverage nlohmann_json::nlohmann_json)
