# The dependency rule: every #include "..." against the layout table of README.md.
add_library(aerie_include_rule STATIC include_rule.cpp)
target_include_directories(aerie_include_rule PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_include_rule PRIVATE aerie_warnings)

aerie_test(include_rule_test SOURCES include_rule_test.cpp LIBS aerie_include_rule)

add_executable(aerie-check-includes check_includes_main.cpp)
target_link_libraries(aerie-check-includes PRIVATE aerie_include_rule aerie_warnings)
target_compile_definitions(aerie-check-includes PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The tree itself obeys the layout table of README.md.
add_test(NAME layout.includes COMMAND aerie-check-includes ${PROJECT_SOURCE_DIR})
