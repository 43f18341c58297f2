# The console's parts, each against its own concept.
aerie_test(console_test
  SOURCES
    console_model_test.cpp
    controls_test.cpp
    events_view_test.cpp
    frame_image_test.cpp
    map_view_test.cpp
    offscreen_renderer_test.cpp
    setup_client_test.cpp
    table_view_test.cpp
  LIBS aerie_console aerie_web)

# aerie-console --snapshot over a real aerie-gs and signed agent traffic on udpm, in a private
# network namespace (udpm_main.cpp, as the other udpm tests): the PNG and its layout stay in
# build/console-test/.
add_executable(console_snapshot_test console_snapshot_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp)
target_link_libraries(console_snapshot_test
  PRIVATE aerie_console aerie_coverage aerie_web aerie_udpm_sandbox GTest::gtest aerie_warnings)
target_include_directories(console_snapshot_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(console_snapshot_test PRIVATE
  AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(console_snapshot_test aerie-console aerie-gs)
gtest_discover_tests(console_snapshot_test DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
