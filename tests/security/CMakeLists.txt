# Attacks on real processes (tests/security/README.md). Every test is labelled `security`; the
# ones that fly a multi-process demo run alone (RUN_SERIAL): five processes at --rate 5 need
# the machine's two cores.

# The attacker harness: joins a fleet's LCM bus, forges, signs as a node, replays; watches the
# bus; runs `aerie demo` and stand-alone daemons.
add_library(aerie_security_attacker STATIC attacker.cpp fleet_watch.cpp demo_run.cpp daemon.cpp)
target_include_directories(aerie_security_attacker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_security_attacker
  PUBLIC aerie_protocol aerie_udpm_sandbox nlohmann_json::nlohmann_json
  PRIVATE aerie_warnings)
target_compile_definitions(aerie_security_attacker PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# security_test(NAME SOURCE [SERIAL]): a udpm test executable (its own network namespace). A
# SERIAL one shares one demo run among its tests, so ctest runs it as one test.
function(security_test name source)
  cmake_parse_arguments(S "SERIAL" "" "LIBS" ${ARGN})
  add_executable(${name} ${source} ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp)
  target_link_libraries(${name} PRIVATE aerie_security_attacker ${S_LIBS} GTest::gtest
                        aerie_warnings)
  target_compile_definitions(${name} PRIVATE
    AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} aerie aerie-gs aerie-agent aerie-sim)
  if(S_SERIAL)
    add_test(NAME security.${name} COMMAND ${name})
    set_tests_properties(security.${name} PROPERTIES
      LABELS security RUN_SERIAL TRUE TIMEOUT 300)
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_PREFIX security.
                         PROPERTIES LABELS security TIMEOUT 120)
  endif()
endfunction()

security_test(demo_flight_attack_test demo_flight_attack_test.cpp SERIAL LIBS aerie_sqlite)
security_test(demo_startup_attack_test demo_startup_attack_test.cpp SERIAL)
security_test(gs_attack_test gs_attack_test.cpp)
security_test(input_attack_test input_attack_test.cpp)
