aerie_test(coverage_test
  SOURCES arena_test.cpp decomposition_test.cpp lanes_test.cpp planner_test.cpp polygon_test.cpp
          sharing_test.cpp
  LIBS aerie_coverage nlohmann_json::nlohmann_json)
