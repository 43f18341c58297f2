# The relay tests send TCP and UDP on loopback only. Before any test runs, the test process
# moves itself into a network namespace of its own (as root), where the UDP link broadcasts on
# lo; see netns.hpp. str2str, when installed, is tested in the same namespace.
find_program(STR2STR str2str)
aerie_test(groundstation_test
  SOURCES
    rtcm_relay_test.cpp
    netns.cpp
    ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_env.cpp
  LIBS aerie_groundstation)
target_compile_definitions(groundstation_test PRIVATE STR2STR="${STR2STR}")

# Mission distribution and fleet view, on the lockstep executor with test agents.
aerie_test(mission_manager_test
  SOURCES mission_manager_test.cpp
  LIBS aerie_groundstation)
