aerie_test(coverage_test SOURCES arena_test.cpp polygon_test.cpp LIBS aerie_coverage)
