# The relay tests send TCP and UDP on loopback only. Before any test runs, the test process
# moves itself into a network namespace of its own (as root), where the UDP link broadcasts on
# lo; see netns.hpp. str2str, when installed, is tested in the same namespace.
find_program(STR2STR str2str)
aerie_test(groundstation_test
  SOURCES
    ntrip_caster_test.cpp
    ntrip_gga_test.cpp
    ntrip_protocol_test.cpp
    ntrip_sourcetable_test.cpp
    rtcm_file_transport_test.cpp
    rtcm_ntrip_transport_test.cpp
    rtcm_relay_core_test.cpp
    rtcm_relay_test.cpp
    rtcm_serial_transport_test.cpp
    rtcm_source_test.cpp
    rtcm_tcp_transport_test.cpp
    rtcm_udp_transport_test.cpp
    netns.cpp
  LIBS aerie_groundstation)
target_compile_definitions(groundstation_test PRIVATE STR2STR="${STR2STR}")

# The mission side, the fleet registry and view, the operator client and the ground-station
# composition, on the lockstep executor with test agents (mission_test_rig.hpp).
aerie_test(mission_manager_test
  SOURCES
    fleet_config_test.cpp
    fleet_registry_test.cpp
    fleet_view_test.cpp
    ground_station_test.cpp
    mission_distribution_test.cpp
    mission_manager_test.cpp
    operator_client_test.cpp
    operator_gateway_test.cpp
    reliable_commands_test.cpp
    replanner_test.cpp
    trial_score_test.cpp
  LIBS aerie_groundstation)
# The telemetry recorder: real SQLite files in a temp dir, the in-process bus on the lockstep
# executor, and a writer process killed with SIGKILL mid-write (aerie-test-recorder-writer).
find_package(SQLite3 REQUIRED)
add_executable(aerie-test-recorder-writer recorder_writer.cpp)
target_link_libraries(aerie-test-recorder-writer PRIVATE aerie_groundstation aerie_warnings)
aerie_test(recorder_test
  SOURCES
    recorder_test.cpp
  LIBS aerie_groundstation SQLite::SQLite3)
add_dependencies(recorder_test aerie-test-recorder-writer)

# The fleet rebuilt from a flight log (aerie replay's model): a synthetic flight recorded by the
# real Recorder, and a recorded lockstep mission against the live fleet view.
aerie_test(logged_fleet_test
  SOURCES logged_fleet_test.cpp
  LIBS aerie_groundstation aerie_sil
  PROPERTIES TIMEOUT 300)

# The recorder on real LCM udpm (a private network namespace, as the protocol udpm tests):
# record, export for the stock lcm-logplayer, and `aerie log replay`.
add_executable(recorder_udpm_test recorder_udpm_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp
 )
target_link_libraries(recorder_udpm_test PRIVATE aerie_groundstation aerie_udpm_sandbox GTest::gtest aerie_warnings)
target_include_directories(recorder_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(recorder_udpm_test PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" LCM_LOGPLAYER="${LCM_LOGPLAYER}")
add_dependencies(recorder_udpm_test aerie)
gtest_discover_tests(recorder_udpm_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# aerie-gs --record and the `aerie log` subcommands on a real file; bad input refused.
add_test(NAME recorder.log_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/log_cli.sh $<TARGET_FILE:aerie> $<TARGET_FILE:aerie-gs>
          ${CMAKE_CURRENT_BINARY_DIR}/log_cli_scratch)
set_tests_properties(recorder.log_cli PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 60)

# `aerie command` against a real aerie-gs process over real LCM udpm (private network namespace,
# as the recorder's udpm test); the same aerie-gs publishes the RTK relay's health on the bus.
add_executable(command_udpm_test command_udpm_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp
 )
target_link_libraries(command_udpm_test PRIVATE aerie_groundstation aerie_udpm_sandbox GTest::gtest aerie_warnings)
target_include_directories(command_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(command_udpm_test PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(command_udpm_test aerie aerie-gs)
gtest_discover_tests(command_udpm_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# A real aerie-gs fed NaN, absurd and out-of-fleet odometry while it re-plans a lost MAV (real LCM
# udpm in a private network namespace, as the command test).
add_executable(hostile_odometry_udpm_test hostile_odometry_udpm_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp
 )
target_link_libraries(hostile_odometry_udpm_test PRIVATE aerie_groundstation aerie_udpm_sandbox GTest::gtest aerie_warnings)
target_include_directories(hostile_odometry_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(hostile_odometry_udpm_test PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hostile_odometry_udpm_test aerie-gs)
gtest_discover_tests(hostile_odometry_udpm_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# The relay core in the loop of a lockstep SIL run: the simulator's base receiver -> relay ->
# both links -> agents' dedup -> simulated GNSS receivers.
aerie_test(relay_sim_test
  SOURCES relay_sim_test.cpp
  LIBS aerie_groundstation aerie_sim)

# The relay's fan-out counted on the wire: a real aerie-gs over real LCM udpm with three agents
# up, one LCM message and one second-link datagram per frame (private network namespace).
add_executable(rtcm_fanout_udpm_test rtcm_fanout_udpm_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp
 )
target_link_libraries(rtcm_fanout_udpm_test PRIVATE aerie_groundstation aerie_udpm_sandbox GTest::gtest aerie_warnings)
target_include_directories(rtcm_fanout_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(rtcm_fanout_udpm_test PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(rtcm_fanout_udpm_test aerie-gs)
gtest_discover_tests(rtcm_fanout_udpm_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)
