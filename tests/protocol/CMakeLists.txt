aerie_test(protocol_test
  SOURCES
    atomic_file_test.cpp
    bounded_read_test.cpp
    child_process_test.cpp
    config_test.cpp
    enum_names_test.cpp
    geodesy_test.cpp
    heartbeat_test.cpp
    inprocess_bus_test.cpp
    lcm_log_writer_test.cpp
    lockstep_executor_test.cpp
    message_checks_test.cpp
    message_io_test.cpp
    message_policy_test.cpp
    messages_test.cpp
    node_key_test.cpp
    params_test.cpp
    points_table_test.cpp
    ramp_profile_test.cpp
    realtime_executor_test.cpp
    rtcm3_test.cpp
    roster_test.cpp
    rtcm_dedup_test.cpp
    signing_test.cpp
    sim_clock_executor_test.cpp
    sqlite_test.cpp
  LIBS aerie_protocol aerie_sqlite)

# Tests on real LCM over UDP multicast, across real processes. Each test process moves itself
# into a network namespace of its own (as root) with a multicast route on its loopback, so tests
# never send on a real interface and cannot hear each other; see udpm_main.cpp.
add_executable(aerie-test-bus-peer bus_peer.cpp)
target_link_libraries(aerie-test-bus-peer PRIVATE aerie_protocol CLI11::CLI11 aerie_warnings)

add_executable(lcm_udpm_test lcm_bus_test.cpp lcm_interop_test.cpp udpm_main.cpp)
target_link_libraries(lcm_udpm_test PRIVATE aerie_protocol aerie_udpm_sandbox GTest::gtest aerie_warnings)
target_include_directories(lcm_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(lcm_udpm_test PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  LCM_LOGGER="${LCM_LOGGER}" LCM_LOGPLAYER="${LCM_LOGPLAYER}")
add_dependencies(lcm_udpm_test aerie-test-bus-peer)
gtest_discover_tests(lcm_udpm_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)
