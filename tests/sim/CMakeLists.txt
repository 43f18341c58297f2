aerie_test(sim_test
  SOURCES
    follower_lag_test.cpp
    rtcm_base_test.cpp
    scenario_test.cpp
    sim_hal_test.cpp
    world_test.cpp
  LIBS aerie_sim)

# aerie-sim in real time: 1 s of wall time at 10x on an in-process LCM URL, RTCM on a free port.
add_test(NAME aerie_sim_realtime_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/realtime_smoke.sh $<TARGET_FILE:aerie>
                 $<TARGET_FILE:aerie-sim> ${PROJECT_SOURCE_DIR}/deploy/scenarios/ch3.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/realtime_smoke_scratch)
set_tests_properties(aerie_sim_realtime_smoke PROPERTIES TIMEOUT 30
                     PASS_REGULAR_EXPRESSION "simulated (9|10)\\.[0-9]+ s")

# The real-time multi-process mode: the aerie-sim binary on LCM over UDP multicast in the test's
# private network namespace (see tests/protocol/udpm_main.cpp), this process as the agent. Links
# only aerie_hal_sim and aerie_hal_sim_camera (no world), as an agent process with a camera does.
add_executable(sim_udpm_test multiprocess_test.cpp ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp
                            )
target_link_libraries(sim_udpm_test PRIVATE aerie_hal_sim aerie_hal_sim_camera aerie_udpm_sandbox GTest::gtest
                      aerie_warnings)
target_include_directories(sim_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sim_udpm_test PRIVATE
  AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(sim_udpm_test aerie-sim)
gtest_discover_tests(sim_udpm_test DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)
