find_package(GTest REQUIRED)
include(GoogleTest)

# aerie_test(NAME SOURCES... LIBS libs...): one test executable; each TEST is its own ctest test.
function(aerie_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main aerie_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 ${T_PROPERTIES})
endfunction()

add_subdirectory(protocol)
add_subdirectory(coverage)
add_subdirectory(semaphore)
add_subdirectory(cli)
add_subdirectory(groundstation)
add_subdirectory(web)
add_subdirectory(console)
add_subdirectory(sim)
add_subdirectory(sil)
add_subdirectory(agent)
add_subdirectory(security)
add_subdirectory(layout)
add_subdirectory(deploy)
# The HAL's backends, its own executable beside agent/'s tests.
add_subdirectory(agent/hal)
# Object detection on rendered frames, its own executable beside agent/'s tests.
add_subdirectory(agent/perception)
# Multi-target tracking of the objects.
add_subdirectory(agent/tracking)
add_subdirectory(agent/pickup)
